// A capture take: marker tracks sampled at one frame rate. Positions in mm, gaps as NaN.
// Row i of every track is frame first_frame + i, at time (first_frame + i) / frame_rate_hz.
// Frames count from 0 here; file formats that count from 1 (C3D, TRC) add 1 on the way out.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "mocap/status.h"
#include "mocap/take/bvh_record.h"
#include "mocap/take/c3d_record.h"

namespace mocap {

// One index type for samples: a take's row (frame) indices are int64_t, the rows of its
// #frames by 3 matrices Eigen::Index, and the two are the same type (see docs/design.md).
static_assert(std::is_same_v<Eigen::Index, int64_t>,
              "sample indices: Eigen::Index and int64_t must be one type");

// What a point holds. Only markers (positions) are cleaned, fitted, edited and drawn as
// paths; the others, such as the joint angles, forces, moments and powers that Plug-in Gait
// or pyCGM2 store as C3D points (listed in POINT:ANGLES, FORCES, MOMENTS, POWERS), are
// carried through untouched.
enum class PointKind { kMarker, kAngle, kForce, kMoment, kPower, kScalar, kReaction, kOther };
// "marker", "angle", "force", "moment", "power", "scalar", "reaction", "other".
const char* PointKindName(PointKind kind);
// The kind PointKindName gives that name (exactly), or nothing.
std::optional<PointKind> ParsePointKind(std::string_view name);

struct Track {
  std::string name;
  // #frames by 3, mm (for a point that is not a marker, the file's values in their own
  // units: degrees, N, Nmm, W). A row with any non-finite coordinate is a gap.
  Eigen::MatrixX3d positions_mm;
  // Empty, or #frames: the capture system's per-sample residual (mm); negative means the
  // system marked the sample invalid. Kept so that writers can put it back.
  Eigen::VectorXd residuals;
  // (Last, so that {name, positions, residuals} still builds a track.)
  PointKind kind = PointKind::kMarker;
  // The step (mm) in which the source file stored this track's coordinates: a C3D integer
  // file's scale factor, 10^-d of the units for a text file printed with d decimals; 0 when
  // unknown or practically continuous (floats). A floor for the noise estimate: samples
  // rounded to a step q carry at least q / sqrt(12) of noise. For a point that is not a
  // marker it is in that quantity's own units, as its values are.
  double quantum_mm = 0.0;
  // The noise sigma (mm, per axis) of the capture behind this track, when the track is no
  // longer that capture: a cleanup's output is a fit, far smoother than what was captured,
  // and records the sigma it estimated on the capture. 0 when unknown (a capture itself).
  // A floor for the noise estimate, as quantum_mm is, so that cleaning a cleaned take judges
  // spikes and tolerance against the capture's noise and not the fit's.
  double capture_sigma_mm = 0.0;
  // The label the source file gave this point when it differs from `name`: a label the file
  // repeats is renamed on reading so that names are unique (LABEL#2, LABEL#3, ..., see
  // take/labels.h), and writers put this label back. Empty when `name` is the file's label.
  std::string file_label;

  int64_t FrameCount() const { return positions_mm.rows(); }
  // The label a writer writes: file_label when set, else name.
  const std::string& FileLabel() const { return file_label.empty() ? name : file_label; }
  bool IsValid(int64_t row) const { return positions_mm.row(row).allFinite(); }
  int64_t ValidCount() const;
  bool IsMarker() const { return kind == PointKind::kMarker; }
};

// Rows first..last (inclusive).
struct FrameRange {
  int64_t first = 0;
  int64_t last = -1;
  int64_t size() const { return last - first + 1; }
};

// The maximal runs of valid (gap-free) rows of a track, in order.
std::vector<FrameRange> ValidRanges(const Track& track);
// The maximal runs of gap rows, in order.
std::vector<FrameRange> GapRanges(const Track& track);

struct GapSummary {
  int64_t gaps = 0;            // runs of missing samples
  int64_t missing_frames = 0;  // samples missing in all
  int64_t longest_gap_frames = 0;
};
GapSummary SummarizeGaps(const Track& track);

struct Take {
  double frame_rate_hz = 0.0;
  int64_t first_frame = 0;
  // The number the source file gives the frame at time 0 (1 for C3D, TRC and BVH, 0 for
  // mocap's CSV), so that reports can name frames as the file does.
  int frame_number_base = 0;
  // The format the take was read from ("C3D", "TRC", ...), for reports.
  std::string source_format;
  std::vector<Track> tracks;
  // Everything else the source file carried, as ordered key/value text, so that a writer of
  // the same format can put it back (e.g. header fields). Writers that have a place for a
  // key keep it; the others ignore it.
  std::vector<std::pair<std::string, std::string>> properties;
  // Read from a C3D file: its parameters, analog data, events and storage (see c3d_record.h).
  std::optional<C3dRecord> c3d;
  // Read from a BVH file: its skeleton and motion values (see bvh_record.h).
  std::optional<BvhRecord> bvh;

  int64_t FrameCount() const { return tracks.empty() ? 0 : tracks.front().FrameCount(); }
  double Time(int64_t row) const { return static_cast<double>(first_frame + row) / frame_rate_hz; }
  double StartTime() const { return Time(0); }
  double EndTime() const { return Time(FrameCount() - 1); }
  // The first track with this name, or nullptr (names are unique in a take read from a file,
  // see take/labels.h).
  const Track* FindTrack(const std::string& name) const;
  // The value of a property, or an empty string.
  std::string Property(const std::string& key) const;

  // What every writer can represent and every reader gives back: the rate within
  // [kMinFrameRateHz, kMaxFrameRateHz], |first_frame| within kMaxFirstFrame, every track
  // the same frame count, residuals empty or sized, capture sigmas within
  // kMaxCaptureSigmaMm and every coordinate within kMaxCoordinateMm (take/limits.h). The
  // first bound broken is an error naming the field, its value and the bound.
  Status Validate() const;
};

// OK when every coordinate (gaps aside) lies within kMaxCoordinateMm; else an error naming
// the point, its frame (as its file numbers it) and the value. The other kinds of point
// hold their own units; the same bound keeps their numbers and squares finite.
Status CheckCoordinates(const Take& take);

// A copy of the take without its BVH record (for a writer that replaces it: the record's
// rows are not copied only to be dropped). Keep it beside Take: it names every field.
Take CopyWithoutBvh(const Take& take);

}  // namespace mocap
