// Everything a C3D file carries besides the marker positions, kept with the take so that a
// C3D writer can put it back: the parameter section (every group and parameter, in order),
// the header's event block, the analog samples as stored, the storage format, and the
// per-sample camera masks. Pure data: io/c3d.h reads and writes it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mocap {

enum class C3dProcessor : uint8_t { kIntel = 84, kDec = 85, kMips = 86 };

struct C3dGroup {
  int id = 0;  // positive here (the file stores groups as -id)
  std::string name;
  std::string description;
  bool locked = false;
};

struct C3dParameter {
  enum Type : int8_t { kChar = -1, kByte = 1, kInt16 = 2, kFloat = 4 };

  int group_id = 0;  // the C3dGroup::id it belongs to
  std::string name;
  std::string description;
  bool locked = false;
  Type type = kChar;
  std::vector<int> dimensions;  // empty for a scalar; FORTRAN order, first varies fastest
  // The values in this machine's byte order (IEEE floats, little- or big-endian as native):
  // element count x |type| bytes.
  std::vector<uint8_t> data;

  size_t ElementCount() const;
  // Numeric values (byte, int16 as signed, float); empty for char data.
  std::vector<double> Numbers() const;
  // Char data as strings: one per column (dimensions[0] characters each), right-trimmed.
  std::vector<std::string> Strings() const;

  static C3dParameter Int16s(int group_id, std::string name, const std::vector<int>& values,
                             bool scalar = true);
  static C3dParameter Floats(int group_id, std::string name, const std::vector<float>& values,
                             bool scalar = true);
  static C3dParameter Text(int group_id, std::string name, const std::vector<std::string>& values,
                           bool scalar = false);
};

struct C3dRecord {
  C3dProcessor processor = C3dProcessor::kIntel;
  bool float_storage = true;  // POINT:SCALE < 0
  double point_scale = -0.1;  // POINT:SCALE as read (its magnitude scales the residuals)
  double unit_to_mm = 1.0;    // POINT:UNITS as a factor (m: 1000)
  std::string units = "mm";   // POINT:UNITS as read
  std::vector<C3dGroup> groups;
  std::vector<C3dParameter> parameters;
  // The header's words 148..234: the label/range section key and block, the 4-character
  // event label key, and up to 18 events (time in s, display flag, 4-character label).
  struct HeaderEvents {
    uint16_t label_range_key = 0;
    uint16_t label_range_block = 0;
    uint16_t four_char_key = 12345;
    uint16_t count = 0;
    std::array<float, 18> times{};
    std::array<uint8_t, 18> display{};
    std::array<std::array<char, 4>, 18> labels{};
  } header_events;
  uint16_t max_interpolation_gap = 10;  // header word 6

  // Analog: samples_per_frame rows per point frame, one column per channel, the raw stored
  // values (int16 or float as stored; scale and offset in ANALOG:* are not applied).
  int analog_samples_per_frame = 0;
  Eigen::MatrixXd analog;
  // The high byte of each point's fourth word (cameras that saw it), #frames by #points.
  Eigen::Matrix<uint8_t, Eigen::Dynamic, Eigen::Dynamic> camera_masks;

  const C3dGroup* FindGroup(const std::string& name) const;
  const C3dParameter* Find(const std::string& group, const std::string& name) const;
  C3dParameter* Find(const std::string& group, const std::string& name);
  // Adds the group if absent and returns its id; 0 if all 127 ids are taken.
  int EnsureGroup(const std::string& name, const std::string& description);
  // Replaces the parameter of that group and name, or appends it; false if the group could
  // not be added.
  bool Set(const std::string& group, C3dParameter parameter);
  void Remove(const std::string& group, const std::string& name);
  // Calibrated analog values: (raw - ANALOG:OFFSET) * ANALOG:SCALE * ANALOG:GEN_SCALE.
  Eigen::MatrixXd CalibratedAnalog() const;
  std::vector<std::string> AnalogLabels() const;
};

}  // namespace mocap
