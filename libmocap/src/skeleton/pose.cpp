#include "mocap/skeleton/pose.h"

#include <cmath>

#include "internal/number_text.h"

namespace mocap {
namespace {

// A joint's three angles (degrees, in its completed order) from a row; 0 for missing axes.
Eigen::Vector3d Angles(const SkeletonJoint& joint, const Eigen::VectorXd& row) {
  Eigen::Vector3d angles = Eigen::Vector3d::Zero();
  for (size_t c = 0; c < joint.rotation_columns.size(); ++c)
    angles[static_cast<Eigen::Index>(c)] = row[joint.rotation_columns[c]];
  return angles;
}

}  // namespace

Pose PoseFromChannels(const Skeleton& skeleton, const Eigen::VectorXd& row) {
  Pose pose;
  pose.rotations.reserve(skeleton.joints.size());
  pose.translations_mm.reserve(skeleton.joints.size());
  for (const SkeletonJoint& joint : skeleton.joints) {
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    for (int a = 0; a < 3; ++a) {
      const int column = joint.position_columns[static_cast<size_t>(a)];
      if (column >= 0) t[a] = row[column] * skeleton.unit_mm;
    }
    pose.translations_mm.push_back(t);
    pose.rotations.push_back(joint.rotation_axes.empty()
                                 ? Eigen::Quaterniond::Identity()
                                 : QuaternionFromEuler(joint.order, Angles(joint, row)));
  }
  return pose;
}

Result<Eigen::VectorXd> ChannelsFromPose(const Skeleton& skeleton, const Pose& pose,
                                         const Eigen::VectorXd& near_row,
                                         double missing_angle_deg) {
  Eigen::VectorXd row = near_row;
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    const SkeletonJoint& joint = skeleton.joints[j];
    for (int a = 0; a < 3; ++a) {
      const int column = joint.position_columns[static_cast<size_t>(a)];
      if (column >= 0) row[column] = pose.translations_mm[j][a] / skeleton.unit_mm;
    }
    const size_t have = joint.rotation_axes.size();
    if (have == 0) continue;
    const Eigen::Vector3d angles =
        EulerFromQuaternion(joint.order, pose.rotations[j], Angles(joint, near_row));
    for (size_t c = 0; c < 3; ++c) {
      if (c < have) {
        row[joint.rotation_columns[c]] = angles[static_cast<Eigen::Index>(c)];
        continue;
      }
      const double missing =
          std::remainder(angles[static_cast<Eigen::Index>(c)], 360.0);  // in [-180, 180]
      if (std::abs(missing) > missing_angle_deg) {
        return Status(ErrorCode::kInvalidArgument,
                      "joint '" + joint.name + "' has rotation channels for " +
                          joint.order.Name().substr(0, have) + " only, but the pose turns it by " +
                          internal::NumberText(missing) + " degrees about " +
                          static_cast<char>('X' + joint.order.axes[c]));
      }
    }
  }
  return row;
}

Pose InterpolatePoses(const Pose& a, const Pose& b, double s) {
  Pose out = a;
  if (s == 0.0) return out;
  for (size_t j = 0; j < a.rotations.size(); ++j) {
    out.rotations[j] = a.rotations[j].slerp(s, b.rotations[j]).normalized();
    out.translations_mm[j] = (1.0 - s) * a.translations_mm[j] + s * b.translations_mm[j];
  }
  return out;
}

}  // namespace mocap
