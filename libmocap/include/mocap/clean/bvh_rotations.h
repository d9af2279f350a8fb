// The cleanup of a BVH file's rotations, joint by joint, on the rotations themselves (the
// orientation track of each joint as unit quaternions, skeleton/pose.h), never on the Euler
// angles as numbers:
//
// - Euler wraps and gimbal flips: a row whose angles are not the representation of its
//   rotation nearest the previous output row (a channel that jumps by a whole turn, or the
//   triple that jumps to the other Euler solution (θ1 + 180, 180 - θ2, θ3 + 180)) while some
//   channel jumps by more than `text_jump_deg` is rewritten as the nearest one
//   (EulerFromQuaternion's unwrap rule, ChannelsFromPose): the same rotation, new text. The
//   rows after it follow (each is compared with the previous output row). A real rotation
//   that passes near gimbal lock, where the outer angles swing fast while the rotation
//   barely changes, is the nearest representation already and stays as written.
// - Spikes: FindRotationSpikes (fit/rotation_spikes.h) on the track; a spike row gets the
//   spherical quadratic of its neighbours, its angles nearest the previous output row.
// - Jitter: by default every other row stays as captured, its text byte for byte; with
//   `smooth`, a row gets the joint's fitted rotation motion R(t_k) (FitRotation) where that
//   is within tolerance_deg of the captured rotation (else it stays as captured).
//
// A joint with fewer than three rotation channels has only whole-turn wraps, and a spike
// row's angles about its missing axes are dropped (the rotation projected on its channels).
//
// So every output row that is not a spike represents the captured rotation to rounding
// (1e-9 degrees; with `smooth`, to tolerance_deg), and a row the cleanup does not change
// keeps its text. A changed angle is written with as many decimals as the value it replaces
// (a wrap or a flip of decimal text is then exact), or in the shortest text that reads back
// exactly where that value had no decimal point.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mocap/fit/rotation_spikes.h"
#include "mocap/status.h"
#include "mocap/take/bvh_record.h"

namespace mocap {

struct BvhRotationCleanOptions {
  bool fix_wraps = true;      // rewrite Euler wraps and gimbal flips (the same rotation)
  bool remove_spikes = true;  // replace rotation spikes
  RotationSpikeOptions spikes;
  // A row is a text discontinuity only where one of its channels jumps by more than this
  // from the previous output row (degrees, in (0, 360)); below it (a fast but real swing
  // of the outer angles near gimbal lock) the row is left as written.
  double text_jump_deg = 90.0;
  // Write the fitted rotation motion at the rows that are not spikes (within tolerance).
  bool smooth = false;
  // The rotation tolerance (degrees, > 0): with `smooth`, the largest change at a row that
  // is not a spike; empty (the default): automatic from each joint's jitter
  // (AutomaticTolerance of its sigma, never below tolerance_floor_deg).
  std::optional<double> tolerance_deg;
  double tolerance_floor_deg = 0.01;  // >= 0

  // Ok, or kInvalidArgument naming the first field out of its range (the spike options'
  // with them).
  Status Validate() const;
};

struct JointRotationReport {
  std::string name;
  std::string order;  // the rotation channels' axes in file order ("ZYX")
  double noise_sigma_deg = 0.0;
  double spike_threshold_deg = 0.0;  // the track-wide part (RotationSpikes::threshold_deg)
  double tolerance_deg = 0.0;
  std::vector<int64_t> spike_rows;  // rows replaced as spikes
  // Places (between a row and the one before) where the input's text jumped by a whole turn
  // (wraps) or to the other Euler solution (flips) and the output does not.
  int64_t euler_wraps = 0, gimbal_flips = 0;
  int64_t rows_rewritten = 0;  // rows with new text for the same rotation
  int64_t rows_smoothed = 0;   // rows given R(t_k) (with `smooth`)
  int64_t rows_changed = 0;    // rows whose text differs from the input's
  // The largest rotation angle between output and input at rows that are not spikes (the
  // guarantee: at most tolerance_deg, and about 1e-12 without `smooth`), and at the spikes.
  double max_change_deg = 0.0;
  double max_spike_change_deg = 0.0;
};

struct BvhRotationClean {
  BvhRecord record;                         // the input with the changed rows rewritten
  std::vector<JointRotationReport> joints;  // every joint with rotation channels, file order
};

// The record is taken by value (moved in, it is cleaned in place). Fails (kInvalidArgument)
// on invalid options, a record SkeletonFromBvh refuses, or motion text of another shape
// than the values.
Result<BvhRotationClean> CleanBvhRotations(BvhRecord record,
                                           const BvhRotationCleanOptions& options = {});

}  // namespace mocap
