// BVH (Biovision hierarchy): a skeleton (HIERARCHY: ROOT/JOINT/End Site with OFFSET and
// CHANNELS, any rotation order per joint) and its motion (MOTION: Frames, Frame Time, one
// row of channel values per frame).
//
// Reading runs forward kinematics: each joint's local transform is
// Translate(OFFSET + position channels) * R(c1) * R(c2) * R(c3) for its rotation channels
// in file order (degrees), composed from the root down; the world position of every joint
// and End Site becomes a marker-like track (End Sites as "<parent>_End"), so fitting,
// editing and plotting apply to joints. The root's track is its translation: the editable
// trajectory. A UTF-8 byte order mark is skipped; names are bytes (any encoding, kept and
// written back exactly). 'Frame Time' must give a frame rate of 0.001 to 1e6 Hz
// (take/limits.h); 'Frames' is only compared with the rows. Writing puts back the skeleton
// and every rotation exactly as written; the root position channels follow the root track
// (unchanged values keep their original text); a first frame other than 0 is refused (BVH
// has none). Track::quantum_mm is 0: the tracks are computed world positions, not
// numbers the file printed.
#pragma once

#include <string>
#include <string_view>

#include "mocap/io/csv.h"
#include "mocap/take/take.h"

namespace mocap {

// The deepest hierarchy read or written: a ROOT is level 1, each JOINT or End Site inside
// another one level more. Deeper nesting is an error naming its line (no real skeleton
// comes near it; a limit keeps the writer's indentation, quadratic in the depth, small).
constexpr int kMaxBvhDepth = 1000;

struct BvhReadOptions {
  // BVH has no unit; one file unit in mm (10: centimetres), as the file's exporter used.
  double unit_mm = 10.0;

  // Ok, or kInvalidArgument when unit_mm is not in [kMinBvhUnitMm, kMaxBvhUnitMm] (1e-6 to 1e6,
  // take/limits.h; positions are offsets times unit_mm, and the writer divides by it).
  Status Validate() const;
};

Result<TakeRead> ParseBvh(std::string_view text, const std::string& source,
                          const BvhReadOptions& options = {});
Result<TakeRead> ReadBvh(const std::string& path, const BvhReadOptions& options = {});

// Needs the skeleton of a take read from BVH (Take::bvh) and its root track; a skeleton
// built in code must list parents before children and nest at most kMaxBvhDepth levels.
Result<std::string> FormatBvh(const Take& take);
Status WriteBvh(const Take& take, const std::string& path);

// The world positions (mm) of every joint at one frame of motion values.
std::vector<Eigen::Vector3d> BvhJointPositions(const BvhRecord& record,
                                               const Eigen::VectorXd& frame_values);

}  // namespace mocap
