#include "mocap/skeleton/skeleton.h"

namespace mocap {
namespace {

Status JointError(const BvhJoint& joint, const std::string& what) {
  return Status(ErrorCode::kInvalidArgument, "BVH skeleton: joint '" + joint.name + "' " + what);
}

// The joint's channels sorted into positions and rotations, the order completed.
Status ReadChannels(const BvhJoint& joint, int channel_count, SkeletonJoint* out) {
  for (size_t c = 0; c < joint.channels.size(); ++c) {
    const int column = joint.first_channel + static_cast<int>(c);
    if (column < 0 || column >= channel_count) {
      return JointError(joint, "has channel column " + std::to_string(column) + " of " +
                                   std::to_string(channel_count));
    }
    const int kind = static_cast<int>(joint.channels[c]);
    if (kind < 3) {
      if (out->position_columns[static_cast<size_t>(kind)] >= 0)
        return JointError(joint, "repeats a position channel");
      out->position_columns[static_cast<size_t>(kind)] = column;
      continue;
    }
    const int axis = kind - 3;
    for (int a : out->rotation_axes) {
      if (a == axis)
        return JointError(joint, std::string("repeats the rotation axis ") +
                                     static_cast<char>('X' + axis) +
                                     "; only orders of three distinct axes are supported");
    }
    out->rotation_axes.push_back(axis);
    out->rotation_columns.push_back(column);
  }
  std::vector<int> axes = out->rotation_axes;
  for (int a = 0; a < 3 && !axes.empty(); ++a) {
    bool present = false;
    for (int b : axes) present = present || b == a;
    if (!present) axes.push_back(a);
  }
  if (!axes.empty()) out->order.axes = {axes[0], axes[1], axes[2]};
  return Status::Ok();
}

}  // namespace

int Skeleton::Find(const std::string& name) const {
  for (size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].name == name) return static_cast<int>(j);
  }
  return -1;
}

Result<Skeleton> SkeletonFromBvh(const BvhRecord& record) {
  Skeleton skeleton;
  skeleton.channel_count = record.channel_count;
  skeleton.unit_mm = record.unit_mm;
  for (size_t j = 0; j < record.joints.size(); ++j) {
    const BvhJoint& joint = record.joints[j];
    if (joint.parent >= static_cast<int>(j))
      return JointError(joint, "comes before its parent " + std::to_string(joint.parent));
    SkeletonJoint out;
    out.name = joint.name;
    out.parent = joint.parent;
    out.end_site = joint.end_site;
    out.offset_mm = joint.offset * record.unit_mm;
    if (Status s = ReadChannels(joint, record.channel_count, &out); !s.ok()) return s;
    skeleton.joints.push_back(std::move(out));
  }
  return skeleton;
}

}  // namespace mocap
