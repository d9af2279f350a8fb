// Forward kinematics: a pose (pose.h) to the world positions of a skeleton's joints. Each
// joint's local transform is Translate(offset + translation) · rotation, composed from the
// root down, as the BVH reader (io/bvh.h) computes its tracks.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "mocap/skeleton/pose.h"
#include "mocap/skeleton/skeleton.h"

namespace mocap {

struct JointFrames {
  std::vector<Eigen::Vector3d> positions_mm;     // per joint, world position
  std::vector<Eigen::Quaterniond> orientations;  // per joint, world rotation of its axes
};

// World positions (mm) and orientations of every joint; the pose must hold one rotation and
// one translation per joint (MOCAP_CHECK).
JointFrames ForwardKinematics(const Skeleton& skeleton, const Pose& pose);

}  // namespace mocap
