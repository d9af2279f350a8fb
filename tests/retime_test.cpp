// A BVH motion on a new clock (skeleton/retime.h): whole frames copied as written, others by
// slerp of the frames around them, bones rigid, angles unwrapped, the root moved.
#include "mocap/skeleton/retime.h"

#include <gtest/gtest.h>

#include <cmath>

#include "capture_data.h"
#include "mocap/io/bvh.h"
#include "mocap/skeleton/forward_kinematics.h"
#include "mocap/skeleton/pose.h"
#include "mocap/skeleton/skeleton.h"

namespace mocap {
namespace {

constexpr double kRotationTol = 1e-9;  // quaternion components
constexpr double kLengthTolMm = 1e-9;

double RotationDistance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
}

BvhRecord ReadRecord(const std::string& file) {
  Result<TakeRead> read = ReadBvh(testing::CapturePath(file));
  EXPECT_TRUE(read.ok()) << read.status().ToString();
  return *read->take.bvh;
}

TEST(Retime, WholeFramesAreCopiedAsWritten) {
  MOCAP_NEED_CAPTURE_DATA();
  const BvhRecord record = ReadRecord("cmu_131_01.bvh");
  BvhRetiming retiming;
  retiming.source_frames = Eigen::VectorXd::LinSpaced(
      record.motion.rows(), 0.0, static_cast<double>(record.motion.rows() - 1));
  Result<BvhRecord> out = RetimeBvhMotion(record, retiming);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  ASSERT_EQ(out->motion_text.size(), record.motion_text.size());
  int64_t differing = 0, first = -1;
  for (size_t f = 0; f < record.motion_text.size(); ++f) {
    if (out->motion_text[f] == record.motion_text[f]) continue;
    if (first < 0) first = static_cast<int64_t>(f);
    ++differing;
  }
  EXPECT_EQ(differing, 0) << "rows differ, the first " << first;
  EXPECT_TRUE(out->motion == record.motion);
}

TEST(Retime, BetweenFramesBySlerpWithRigidBones) {
  MOCAP_NEED_CAPTURE_DATA();
  for (const char* file : {"cmu_131_01.bvh", "cmu_131_03.bvh"}) {
    const BvhRecord record = ReadRecord(file);
    Result<Skeleton> skeleton = SkeletonFromBvh(record);
    ASSERT_TRUE(skeleton.ok());
    const Eigen::Index rows = record.motion.rows();
    // Slower, starting between frames: 0.3, 0.9, 1.5, ...
    const Eigen::Index count = static_cast<Eigen::Index>((rows - 1.3) / 0.6);
    BvhRetiming retiming;
    retiming.source_frames.resize(count);
    for (Eigen::Index k = 0; k < count; ++k) retiming.source_frames[k] = 0.3 + 0.6 * k;
    Result<BvhRecord> out = RetimeBvhMotion(record, retiming);
    ASSERT_TRUE(out.ok()) << out.status().ToString();
    ASSERT_EQ(out->motion.rows(), count);
    ASSERT_EQ(static_cast<Eigen::Index>(out->motion_text.size()), count);
    double worst_rotation = 0.0, worst_length = 0.0, worst_step_deg = 0.0;
    for (Eigen::Index k = 0; k < count; ++k) {
      const double u = retiming.source_frames[k];
      const Eigen::Index i = static_cast<Eigen::Index>(std::floor(u));
      const Pose a = PoseFromChannels(*skeleton, record.motion.row(i).transpose());
      const Pose b = PoseFromChannels(*skeleton, record.motion.row(i + 1).transpose());
      const Pose got = PoseFromChannels(*skeleton, out->motion.row(k).transpose());
      for (size_t j = 0; j < skeleton->joints.size(); ++j) {
        const Eigen::Quaterniond want = a.rotations[j].slerp(u - i, b.rotations[j]);
        worst_rotation = std::max(worst_rotation, RotationDistance(got.rotations[j], want));
      }
      const JointFrames f = ForwardKinematics(*skeleton, got);
      for (size_t j = 0; j < skeleton->joints.size(); ++j) {
        const int p = skeleton->joints[j].parent;
        if (p < 0) continue;
        const double length = (f.positions_mm[j] - f.positions_mm[static_cast<size_t>(p)]).norm();
        worst_length =
            std::max(worst_length, std::abs(length - skeleton->joints[j].offset_mm.norm()));
      }
      if (k > 0)
        worst_step_deg = std::max(
            worst_step_deg, (out->motion.row(k) - out->motion.row(k - 1)).cwiseAbs().maxCoeff());
      // The text reads back to the values.
      for (Eigen::Index c = 0; c < out->motion.cols(); ++c) {
        ASSERT_EQ(std::stod(out->motion_text[static_cast<size_t>(k)][static_cast<size_t>(c)]),
                  out->motion(k, c));
      }
    }
    EXPECT_LT(worst_rotation, kRotationTol) << file;
    EXPECT_LT(worst_length, kLengthTolMm) << file;
    EXPECT_LT(worst_step_deg, 180.0) << file;
  }
}

const char kTurning[] =
    "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation "
    "Yrotation Xrotation\n End Site\n {\n  OFFSET 1 0 0\n }\n}\nMOTION\nFrames: 3\n"
    "Frame Time: 0.1\n0 0 0 170 0 0\n0 0 0 -170 0 0\n0 0 0 -150 0 0\n";

TEST(Retime, AnglesAreUnwrappedThroughAHalfTurn) {
  Result<TakeRead> read = ParseBvh(kTurning, "turning.bvh");
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  BvhRetiming retiming;
  retiming.source_frames = Eigen::VectorXd::LinSpaced(9, 0.0, 2.0);  // quarter frames
  Result<BvhRecord> out = RetimeBvhMotion(*read->take.bvh, retiming);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  // 170, 175, 180, 185 (the short way, unwrapped near the previous frame, not -175), the
  // second input frame as written (-170), then -165, -160, -155 and -150.
  const double want[] = {170, 175, 180, 185, -170, -165, -160, -155, -150};
  for (Eigen::Index k = 0; k < 9; ++k) EXPECT_NEAR(out->motion(k, 3), want[k], 1e-9) << k;
  EXPECT_EQ(out->motion_text[0][3], "170");
  EXPECT_EQ(out->motion_text[4][3], "-170");
}

TEST(Retime, RootMovesTranslateTheSkeleton) {
  Result<TakeRead> read = ParseBvh(kTurning, "turning.bvh");
  ASSERT_TRUE(read.ok());
  BvhRetiming retiming;
  retiming.source_frames = Eigen::Vector3d(0, 1, 2);
  retiming.root_moves_mm = Eigen::MatrixX3d::Zero(3, 3);
  retiming.root_moves_mm.row(1) << 10, -20, 30;
  Result<BvhRecord> out = RetimeBvhMotion(*read->take.bvh, retiming);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_EQ(out->motion_text[0], read->take.bvh->motion_text[0]);
  EXPECT_NEAR(out->motion(1, 0), 1.0, 1e-12);  // 10 mm at 10 mm per unit
  EXPECT_NEAR(out->motion(1, 1), -2.0, 1e-12);
  EXPECT_NEAR(out->motion(1, 2), 3.0, 1e-12);
  EXPECT_EQ(out->motion_text[1][3], "-170");  // a whole frame: its rotations as written
  // Between frames, a move is added to the interpolated translation.
  retiming.source_frames = Eigen::Vector3d(0, 0.5, 2);
  out = RetimeBvhMotion(*read->take.bvh, retiming);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_NEAR(out->motion(1, 1), -2.0, 1e-12);
  EXPECT_NEAR(out->motion(1, 3), 180.0, 1e-9);  // unwrapped near 170
  retiming.root_moves_mm.resize(2, 3);
  EXPECT_FALSE(RetimeBvhMotion(*read->take.bvh, retiming).ok());
}

}  // namespace
}  // namespace mocap
