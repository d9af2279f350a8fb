// Reading and writing a take in the format its file name ends with. Supported now: .csv
// (mocap's layout, see csv.h, or a Vicon Nexus export, see vicon_csv.h), .c3d, .trc, .bvh.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mocap/io/bvh.h"
#include "mocap/io/c3d.h"
#include "mocap/io/csv.h"
#include "mocap/io/trc.h"
#include "mocap/take/take.h"

namespace mocap {

enum class TakeFormat { kUnknown, kCsv, kC3d, kTrc, kBvh };

// The format for a path, by its extension (case-insensitive).
TakeFormat FormatForPath(const std::string& path);
const char* TakeFormatName(TakeFormat format);

struct ReadTakeOptions {
  // The units of a CSV file's coordinates, over what the file says (a warning when the two
  // differ). Unset (the default): the file decides, mm when it says nothing. C3D, TRC and BVH
  // state their own units; for them this is ignored, with a warning.
  std::optional<CsvUnits> csv_units;

  // One BVH file unit in mm (BVH states no unit). Unset (the default): BvhReadOptions'
  // default, 10 (centimetres); CMU's skeletons are about 56.444 mm per unit. Other formats
  // ignore it, with a warning.
  std::optional<double> bvh_unit_mm;

  // C3D: read the samples a negative residual flags invalid but whose coordinates are not
  // (0, 0, 0) as valid (C3dReadOptions::ignore_residuals). Other formats ignore it, with a
  // warning when it is set.
  bool ignore_residuals = false;

  // Ok, or kInvalidArgument when csv_units holds a value that is not one of CsvUnits', or
  // bvh_unit_mm one that is not a finite number above 0.
  Status Validate() const;
};

// The path must name a regular file (a folder, FIFO or device is an error saying so), and
// every coordinate must lie within kMaxCoordinateMm (take/limits.h). Points of a C3D, TRC or
// CSV file that share a label get unique names (RKNE, RKNE#2, ...: take/labels.h), each
// repeated label a `duplicate_label` warning; the format readers (ParseC3d, ParseTrc, ...)
// leave the labels as the file has them.
Result<TakeRead> ReadTake(const std::string& path, const ReadTakeOptions& options = {});
// The bytes WriteTake writes for the path's format, without writing them (for callers that
// stage several outputs and commit them together, see output_files.h).
Result<std::string> FormatTake(const Take& take, const std::string& path,
                               std::vector<std::string>* warnings = nullptr);
// Written atomically; the format comes from the path.
Status WriteTake(const Take& take, const std::string& path,
                 std::vector<std::string>* warnings = nullptr);

}  // namespace mocap
