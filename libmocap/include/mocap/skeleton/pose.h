// A skeleton's pose at one instant: each joint's local rotation as a unit quaternion and the
// values of its position channels in mm, from a BVH motion row and back into one.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "mocap/skeleton/skeleton.h"
#include "mocap/status.h"

namespace mocap {

struct Pose {
  // Per joint (Skeleton::joints), the rotation R(c1)·R(c2)·R(c3) of its rotation channels
  // (identity for none).
  std::vector<Eigen::Quaterniond> rotations;
  // Per joint, its position channels' values in mm (0 on the axes it has no channel for):
  // the root's translation, added to the offset.
  std::vector<Eigen::Vector3d> translations_mm;
};

// The pose of one motion row (channel_count values, file units and degrees).
Pose PoseFromChannels(const Skeleton& skeleton, const Eigen::VectorXd& row);

// The motion row of a pose, each joint's angles unwrapped near those of `near_row` (the
// previous frame's row: EulerFromQuaternion's rule), positions divided by the unit. A joint
// with fewer than three rotation channels fails (kInvalidArgument, naming it) when the pose
// needs an angle about an axis it has no channel for (above `missing_angle_deg`).
Result<Eigen::VectorXd> ChannelsFromPose(const Skeleton& skeleton, const Pose& pose,
                                         const Eigen::VectorXd& near_row,
                                         double missing_angle_deg = 1e-6);

// The pose between `a` and `b` at fraction `s` in [0, 1]: rotations by slerp (the shorter
// arc), translations linearly; `a` itself at 0.
Pose InterpolatePoses(const Pose& a, const Pose& b, double s);

}  // namespace mocap
