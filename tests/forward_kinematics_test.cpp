// Forward kinematics of the skeleton layer (skeleton/skeleton.h, pose.h,
// forward_kinematics.h) against the BVH reader's joint tracks, on the CMU captures and on a
// small skeleton by hand; pose <-> channels round trips.
#include "mocap/skeleton/forward_kinematics.h"

#include <gtest/gtest.h>

#include "capture_data.h"
#include "mocap/io/bvh.h"
#include "mocap/skeleton/pose.h"
#include "mocap/skeleton/skeleton.h"

namespace mocap {
namespace {

constexpr double kPositionTolMm = 1e-9;

const char kTwoBones[] =
    "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation "
    "Xrotation Yrotation\n JOINT B\n {\n  OFFSET 1 0 0\n  CHANNELS 3 Xrotation Yrotation "
    "Zrotation\n  End Site\n  {\n   OFFSET 0 2 0\n  }\n }\n}\nMOTION\nFrames: 2\nFrame Time: "
    "0.1\n1 2 3 90 0 0 0 0 0\n0 0 0 0 0 0 90 0 0\n";

TEST(ForwardKinematics, TwoBonesByHand) {
  Result<TakeRead> read = ParseBvh(kTwoBones, "two_bones.bvh");
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  Result<Skeleton> skeleton = SkeletonFromBvh(*read->take.bvh);
  ASSERT_TRUE(skeleton.ok());
  ASSERT_EQ(skeleton->joints.size(), 3u);
  EXPECT_EQ(skeleton->joints[0].order.Name(), "ZXY");
  EXPECT_EQ(skeleton->joints[1].order.Name(), "XYZ");
  EXPECT_EQ(skeleton->joints[1].offset_mm, Eigen::Vector3d(10, 0, 0));
  // Frame 1: A at (10, 20, 30) mm turned 90 about Z: B at +y, its end 20 mm further along -x.
  JointFrames f = ForwardKinematics(
      *skeleton, PoseFromChannels(*skeleton, read->take.bvh->motion.row(0).transpose()));
  EXPECT_LT((f.positions_mm[0] - Eigen::Vector3d(10, 20, 30)).norm(), 1e-12);
  EXPECT_LT((f.positions_mm[1] - Eigen::Vector3d(10, 30, 30)).norm(), 1e-12);
  EXPECT_LT((f.positions_mm[2] - Eigen::Vector3d(-10, 30, 30)).norm(), 1e-12);
  // Frame 2: B turned 90 about X: its end at +z.
  f = ForwardKinematics(*skeleton,
                        PoseFromChannels(*skeleton, read->take.bvh->motion.row(1).transpose()));
  EXPECT_LT((f.positions_mm[2] - Eigen::Vector3d(10, 0, 20)).norm(), 1e-12);
}

TEST(ForwardKinematics, MatchesTheReaderOnTheCmuCaptures) {
  MOCAP_NEED_CAPTURE_DATA();
  for (const char* file : {"cmu_131_01.bvh", "cmu_131_03.bvh"}) {
    for (double unit_mm : {10.0, 56.444}) {
      BvhReadOptions options;
      options.unit_mm = unit_mm;
      Result<TakeRead> read = ReadBvh(testing::CapturePath(file), options);
      ASSERT_TRUE(read.ok()) << read.status().ToString();
      const Take& take = read->take;
      Result<Skeleton> skeleton = SkeletonFromBvh(*take.bvh);
      ASSERT_TRUE(skeleton.ok()) << skeleton.status().ToString();
      ASSERT_EQ(skeleton->joints.size(), take.tracks.size());
      double worst = 0.0;
      for (int64_t f = 0; f < take.FrameCount(); ++f) {
        const JointFrames frames = ForwardKinematics(
            *skeleton, PoseFromChannels(*skeleton, take.bvh->motion.row(f).transpose()));
        for (size_t j = 0; j < take.tracks.size(); ++j) {
          worst = std::max(
              worst,
              (frames.positions_mm[j] - take.tracks[j].positions_mm.row(f).transpose()).norm());
        }
      }
      EXPECT_LT(worst, kPositionTolMm) << file << " at " << unit_mm << " mm per unit";
    }
  }
}

TEST(ForwardKinematics, ChannelsFromPoseGiveTheRowBack) {
  MOCAP_NEED_CAPTURE_DATA();
  Result<TakeRead> read = ReadBvh(testing::CapturePath("cmu_131_01.bvh"));
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  const BvhRecord& record = *read->take.bvh;
  Result<Skeleton> skeleton = SkeletonFromBvh(record);
  ASSERT_TRUE(skeleton.ok());
  for (Eigen::Index f = 0; f < record.motion.rows(); f += 7) {
    const Eigen::VectorXd row = record.motion.row(f).transpose();
    Result<Eigen::VectorXd> back =
        ChannelsFromPose(*skeleton, PoseFromChannels(*skeleton, row), row);
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    EXPECT_LT((*back - row).cwiseAbs().maxCoeff(), 1e-9) << "frame " << f;
  }
}

TEST(ForwardKinematics, MissingRotationChannelsAreRefusedByName) {
  const char text[] =
      "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n JOINT B\n"
      " {\n  OFFSET 1 0 0\n  CHANNELS 2 Zrotation Xrotation\n  End Site\n  {\n   OFFSET 0 2 0\n"
      "  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0 10 20\n";
  Result<TakeRead> read = ParseBvh(text, "two_channels.bvh");
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  Result<Skeleton> skeleton = SkeletonFromBvh(*read->take.bvh);
  ASSERT_TRUE(skeleton.ok());
  EXPECT_EQ(skeleton->joints[1].order.Name(), "ZXY");
  Pose pose = PoseFromChannels(*skeleton, read->take.bvh->motion.row(0).transpose());
  const Eigen::VectorXd row = read->take.bvh->motion.row(0).transpose();
  Result<Eigen::VectorXd> same = ChannelsFromPose(*skeleton, pose, row);
  ASSERT_TRUE(same.ok()) << same.status().ToString();
  EXPECT_LT((*same - row).cwiseAbs().maxCoeff(), 1e-9);
  pose.rotations[1] = pose.rotations[1] * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY());
  Result<Eigen::VectorXd> refused = ChannelsFromPose(*skeleton, pose, row);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("joint 'B' has rotation channels for ZX only"),
            std::string::npos)
      << refused.status().message();
}

TEST(ForwardKinematics, RepeatedAxesAreRefused) {
  const char text[] =
      "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation Zrotation\n End Site\n"
      " {\n  OFFSET 0 2 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3\n";
  Result<TakeRead> read = ParseBvh(text, "zxz.bvh");
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  Result<Skeleton> skeleton = SkeletonFromBvh(*read->take.bvh);
  ASSERT_FALSE(skeleton.ok());
  EXPECT_NE(skeleton.status().message().find("joint 'A' repeats the rotation axis Z"),
            std::string::npos)
      << skeleton.status().message();
}

}  // namespace
}  // namespace mocap
