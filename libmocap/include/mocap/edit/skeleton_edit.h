// Edits that turn a skeleton's joints, written into a BVH motion (docs/ik.md):
// - a spatial_translate or reach on one joint that is not a root moves the joint by
//   inverse kinematics: per frame of the range, the chain above it (Edit::chain_root, or
//   DefaultChainRoot) is solved (skeleton/inverse_kinematics.h) so that the joint is at its
//   captured position plus the move blended by the positional displacement function
//   (edit/displacement.h, the edit's shape and continuity), warm-started from the frame
//   before;
// - a rotate turns one joint by angle_deg about an axis of its parent's axes, blended the
//   same way (the paper's spatial translation on the sphere): the joint's rotation at a
//   frame of weight w becomes R(axis, w angle) · R; its children follow by FK.
// Only rotations change, so every bone keeps its length; rows outside the range (and every
// joint outside the chain) keep their values and text.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mocap/edit/edit_list.h"
#include "mocap/skeleton/inverse_kinematics.h"
#include "mocap/skeleton/skeleton.h"
#include "mocap/take/bvh_record.h"

namespace mocap {

// True for an edit that needs the skeleton's rotations: a rotate, or a spatial_translate
// or reach that names joints of which one is not a root. (A spatial edit of roots only,
// or of "all", moves the whole skeleton by the root's move and is not one of these.)
bool IsSkeletonEdit(const Edit& edit, const Skeleton& skeleton);

struct SkeletonEditOptions {
  IkOptions ik;
  // A frame of the range whose goal (or turn) is no larger than this is left as it is: mm
  // for a move, degrees for a turn (>= 0).
  double zero_change = 1e-9;
  // A goal missed by more than this at time_s gets a warning (mm, > 0).
  double reach_tolerance_mm = 1e-6;

  Status Validate() const;
};

// What one skeleton edit did (mocap edit's report).
struct SkeletonEditReport {
  std::string joint;
  std::vector<std::string> chain;        // IK: the solved joints, chain root first; rotate: empty
  int64_t frames_solved = 0;             // rows changed
  double worst_goal_miss_mm = 0.0;       // over the rows solved (IK)
  double goal_miss_at_time_mm = 0.0;     // at the row at time_s (IK; 0 with no row there)
  double max_rotation_change_deg = 0.0;  // over the changed joints and rows
  std::vector<std::string> warnings;     // e.g. a target out of reach
};

// The refusals of ApplySkeletonEdit that need no motion (the joint, the chain, the axis, the
// range): Ok when the edit can be applied to a motion of `skeleton`.
Status CheckSkeletonEdit(const Edit& edit, const Skeleton& skeleton);

// Applies a skeleton edit to `record`'s motion rows. `edit_times_s[k]` is row k's time on
// the clock the edit's time_s and range refer to (non-decreasing; the output's own times
// when no timing edit follows it). Rows with a time inside the open range are changed;
// a changed row's numbers of the changed joints are written in the shortest text that
// reads back exactly, unwrapped near the row's old angles.
// Fails (kInvalidArgument) naming the joint: an edit that is not a skeleton edit, a joint
// named more than once or a root, an unknown chain_root or one not above the joint, a chain
// joint with one or two rotation channels, a rotate on a joint whose channels cannot
// hold the turn, a zero axis, time_s outside the rows.
Result<SkeletonEditReport> ApplySkeletonEdit(const Edit& edit, const Skeleton& skeleton,
                                             const Eigen::VectorXd& edit_times_s, BvhRecord* record,
                                             const SkeletonEditOptions& options = {});

}  // namespace mocap
