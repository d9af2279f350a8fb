#include "mocap/skeleton/forward_kinematics.h"

#include "mocap/check.h"

namespace mocap {

JointFrames ForwardKinematics(const Skeleton& skeleton, const Pose& pose) {
  const size_t n = skeleton.joints.size();
  MOCAP_CHECK(pose.rotations.size() == n && pose.translations_mm.size() == n,
              "a pose with one rotation and translation per joint");
  JointFrames frames;
  frames.positions_mm.resize(n);
  frames.orientations.resize(n);
  for (size_t j = 0; j < n; ++j) {
    const SkeletonJoint& joint = skeleton.joints[j];
    const Eigen::Vector3d local = joint.offset_mm + pose.translations_mm[j];
    if (joint.parent < 0) {
      frames.positions_mm[j] = local;
      frames.orientations[j] = pose.rotations[j];
    } else {
      const size_t p = static_cast<size_t>(joint.parent);
      frames.positions_mm[j] = frames.positions_mm[p] + frames.orientations[p] * local;
      frames.orientations[j] = frames.orientations[p] * pose.rotations[j];
    }
  }
  return frames;
}

}  // namespace mocap
