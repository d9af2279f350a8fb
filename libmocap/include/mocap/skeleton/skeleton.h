// A BVH skeleton as the kinematics need it: joints with their parents, offsets in mm, the
// columns of their position and rotation channels in a motion row, and each joint's rotation
// order. Built from a BvhRecord (take/bvh_record.h), which keeps the file's text besides.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "mocap/skeleton/euler.h"
#include "mocap/status.h"
#include "mocap/take/bvh_record.h"

namespace mocap {

struct SkeletonJoint {
  std::string name;  // an End Site is "<parent>_End", as the reader names its track
  int parent = -1;   // index into Skeleton::joints, -1 for a root; parents come first
  bool end_site = false;
  Eigen::Vector3d offset_mm = Eigen::Vector3d::Zero();
  // For X, Y and Z: the column of the joint's position channel in a motion row, or -1.
  std::array<int, 3> position_columns{-1, -1, -1};
  // The rotation channels in file order: their axes (0 X, 1 Y, 2 Z) and columns (0 to 3).
  std::vector<int> rotation_axes;
  std::vector<int> rotation_columns;
  // The rotation axes completed to three distinct ones (the missing ones appended in X, Y,
  // Z order); the angles of the appended axes are 0. ZYX for a joint without rotations.
  EulerOrder order;
};

struct Skeleton {
  std::vector<SkeletonJoint> joints;  // in file order
  int channel_count = 0;              // values in a motion row
  double unit_mm = 10.0;              // one file unit in mm

  // The index of the joint named `name`, or -1.
  int Find(const std::string& name) const;
  // True for a joint with no parent.
  bool IsRoot(int joint) const { return joints[static_cast<size_t>(joint)].parent < 0; }
};

// The skeleton of a BVH record. Fails (kInvalidArgument, naming the joint) when a parent
// comes after its child, a channel column lies outside the rows, or a joint repeats a
// rotation or position axis (R(Z)·R(X)·R(Z) has no place in the six orders).
Result<Skeleton> SkeletonFromBvh(const BvhRecord& record);

}  // namespace mocap
