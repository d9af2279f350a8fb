// Skeleton edits written into BVH motions (edit/skeleton_edit.h), checked on the file's
// text read back with the project's reader: every bone's length constant to 1e-9 mm at
// every frame, the goal held at time_s to 1e-6 mm, rows outside the range (and joints
// outside the chain) unchanged as text; a rotate of 90° about z by hand, with weight 0 at
// the range's ends; seeded random chains and targets; the refusals.
#include "mocap/edit/skeleton_edit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mocap/io/bvh.h"
#include "mocap/skeleton/forward_kinematics.h"
#include "mocap/skeleton/pose.h"
#include "options_check.h"
#include "portable_random.h"
#include "skeleton_test_util.h"

namespace mocap {
namespace {

using testing::TestJoint;

constexpr double kLengthTolMm = 1e-9;
constexpr double kGoalTolMm = 1e-6;

// The take's text written and read back (what a user gets from the file).
Take RoundTrip(const Take& take) {
  Result<std::string> text = FormatBvh(take);
  EXPECT_TRUE(text.ok()) << text.status().ToString();
  return testing::ParseTestBvh(text.ok() ? *text : "");
}

Eigen::VectorXd Times(const Take& take) {
  Eigen::VectorXd t(take.FrameCount());
  for (int64_t k = 0; k < take.FrameCount(); ++k) t[k] = take.Time(k);
  return t;
}

Edit Named(EditOp op, const std::string& joint, double time_s, TimeRange range) {
  Edit e;
  e.op = op;
  e.markers = {joint};
  e.time_s = time_s;
  e.range = range;
  return e;
}

// Root, then Upper at the origin, Lower 100 mm along x, End 50 mm further: Upper turned
// 90° about z (its parent's axes) puts Lower at (0, 100, 0) and End at (0, 150, 0); a turn
// of Lower puts End at (100, 50, 0).
std::vector<TestJoint> Arm() {
  return {{"Root", -1, {0, 0, 0}, ""},
          {"Upper", 0, {0, 0, 0}},
          {"Lower", 1, {100, 0, 0}},
          {"Lower_End", 2, {50, 0, 0}, "", true}};
}

TEST(Rotate, NinetyDegreesAboutZMovesTheChildrenByHand) {
  const Eigen::MatrixXd motion = Eigen::MatrixXd::Zero(101, 9);  // 1 s at 100 Hz, at rest
  Take take = testing::ParseTestBvh(testing::BvhText(Arm(), motion));
  Result<Skeleton> s = SkeletonFromBvh(*take.bvh);
  ASSERT_TRUE(s.ok());
  Edit e = Named(EditOp::kRotate, "Lower", 0.5, {0.2, 0.8});
  e.axis = Eigen::Vector3d(0, 0, 2);  // any length
  e.angle_deg = 90;
  Result<SkeletonEditReport> r = ApplySkeletonEdit(e, *s, Times(take), &*take.bvh);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->frames_solved, 59);  // the rows strictly inside (0.2, 0.8)
  EXPECT_NEAR(r->max_rotation_change_deg, 90.0, 1e-12);
  const Take out = RoundTrip(take);
  EXPECT_LT(testing::WorstBoneChangeMm(out), kLengthTolMm);
  const auto end = [&](int64_t k) { return Eigen::Vector3d(out.tracks[3].positions_mm.row(k)); };
  EXPECT_LT((end(50) - Eigen::Vector3d(100, 50, 0)).norm(), 1e-12) << end(50).transpose();
  EXPECT_LT(
      (Eigen::Vector3d(out.tracks[2].positions_mm.row(50)) - Eigen::Vector3d(100, 0, 0)).norm(),
      1e-12);
  // Weight 0 at the range's ends: those rows as they were; the next ones barely turned.
  for (int64_t k : {0, 20, 80, 100}) {
    EXPECT_EQ(out.bvh->motion_text[static_cast<size_t>(k)], std::vector<std::string>(9, "0")) << k;
  }
  const double near_start = std::atan2(end(21).y(), end(21).x() - 100) * 180 / M_PI;
  EXPECT_GT(near_start, 0.0);
  EXPECT_LT(near_start, 1.0);  // C1 ends: F rises from 0 with zero slope
  // Upper turned instead: every child follows.
  take = testing::ParseTestBvh(testing::BvhText(Arm(), motion));
  e.markers = {"Upper"};
  ASSERT_TRUE(ApplySkeletonEdit(e, *s, Times(take), &*take.bvh).ok());
  const Take upper = RoundTrip(take);
  EXPECT_LT(
      (Eigen::Vector3d(upper.tracks[2].positions_mm.row(50)) - Eigen::Vector3d(0, 100, 0)).norm(),
      1e-12);
  EXPECT_LT(
      (Eigen::Vector3d(upper.tracks[3].positions_mm.row(50)) - Eigen::Vector3d(0, 150, 0)).norm(),
      1e-12);
}

// The checks of an IK edit's output: bones rigid, the goal held at time_s, rows outside
// the range unchanged, and inside only the chain's rotation columns changed.
void CheckReach(const Take& before, const Take& out, const std::vector<int>& chain_columns,
                const TimeRange& range, int64_t time_row, const Eigen::Vector3d& target,
                size_t end) {
  EXPECT_LT(testing::WorstBoneChangeMm(out), kLengthTolMm);
  EXPECT_LT((Eigen::Vector3d(out.tracks[end].positions_mm.row(time_row)) - target).norm(),
            kGoalTolMm);
  for (int64_t k = 0; k < out.FrameCount(); ++k) {
    const auto& a = before.bvh->motion_text[static_cast<size_t>(k)];
    const auto& b = out.bvh->motion_text[static_cast<size_t>(k)];
    const double t = out.Time(k);
    if (!(t > range.start_s && t < range.end_s)) {
      ASSERT_EQ(a, b) << "row " << k << " outside the range changed";
      continue;
    }
    for (size_t c = 0; c < a.size(); ++c) {
      if (std::find(chain_columns.begin(), chain_columns.end(), static_cast<int>(c)) ==
          chain_columns.end())
        ASSERT_EQ(a[c], b[c]) << "row " << k << " column " << c << " is not on the chain";
    }
  }
}

// Seeded random chains (2 to 4 joints below a moving, turning root), each frame's angles
// a smooth random motion; a reach of the chain's end to a random reachable point at time_s
// (the end where randomly turned rotations put it) over a random range.
TEST(ReachByIk, RandomChainsAndTargets) {
  std::mt19937_64 rng(1622);
  const testing::PortableUniform unit(-1.0, 1.0), length(80.0, 300.0), angle(-40.0, 40.0);
  double worst_miss = 0.0;
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 2 + trial % 3;
    std::vector<TestJoint> joints = {{"Root", -1, {0, 0, 0}}};
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d dir(unit(rng), unit(rng), unit(rng));
      joints.push_back({"J" + std::to_string(i), i, dir.normalized() * length(rng)});
    }
    joints.push_back(
        {"J" + std::to_string(n - 1) + "_End", n, Eigen::Vector3d(0, -length(rng), 0), "", true});
    const Eigen::Index channels = 6 + 3 * n;
    Eigen::MatrixXd motion(120, channels);
    Eigen::VectorXd base(channels), speed(channels);
    for (Eigen::Index c = 0; c < channels; ++c) {
      base[c] = c < 3 ? 100 * unit(rng) : angle(rng);
      speed[c] = unit(rng);
    }
    for (Eigen::Index k = 0; k < motion.rows(); ++k)
      motion.row(k) = (base + 20 * std::sin(0.05 * static_cast<double>(k)) * speed).transpose();
    const Take before = testing::ParseTestBvh(testing::BvhText(joints, motion));
    Take take = before;
    Result<Skeleton> s = SkeletonFromBvh(*take.bvh);
    ASSERT_TRUE(s.ok());
    const int64_t time_row = 40 + trial * 3;
    Eigen::VectorXd turned = motion.row(time_row).transpose();
    for (Eigen::Index c = 6; c < channels; ++c) turned[c] += 0.5 * angle(rng);
    const Eigen::Vector3d target =
        ForwardKinematics(*s, PoseFromChannels(*s, turned)).positions_mm.back();
    const double start = static_cast<double>(time_row - 25 - trial) / 100.0;
    Edit e = Named(EditOp::kReach, joints.back().name, static_cast<double>(time_row) / 100.0,
                   {start, static_cast<double>(time_row + 25 - trial) / 100.0});
    e.vector_mm = target;
    e.chain_root = "J0";
    if (trial % 2 == 1) e.options.continuity = Continuity::kC2;
    Result<SkeletonEditReport> r = ApplySkeletonEdit(e, *s, Times(take), &*take.bvh);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    EXPECT_TRUE(r->warnings.empty()) << r->warnings[0];
    EXPECT_EQ(r->chain.size(), static_cast<size_t>(n));
    EXPECT_EQ(r->frames_solved, 49);
    std::vector<int> columns;
    for (int c = 6; c < channels; ++c) columns.push_back(c);
    CheckReach(before, RoundTrip(take), columns, e.range, time_row, target, joints.size() - 1);
    worst_miss = std::max(worst_miss, r->worst_goal_miss_mm);
  }
  std::cout << "12 random chains: worst goal miss over the ranges " << worst_miss << " mm\n";
}

// A spatial_translate by IK: the end moves by the displacement function times the move at
// every frame of the range (its captured position plus w(t) delta), exactly at time_s.
TEST(ReachByIk, ASpatialTranslateFollowsTheDisplacementFunction) {
  Eigen::MatrixXd motion = Eigen::MatrixXd::Zero(101, 9);
  for (Eigen::Index k = 0; k < motion.rows(); ++k) {
    motion(k, 3) = 10 + 0.2 * static_cast<double>(k);  // Upper's z turn
    motion(k, 6) = 40;                                 // the elbow bent
  }
  const Take before = testing::ParseTestBvh(testing::BvhText(Arm(), motion));
  Take take = before;
  Result<Skeleton> s = SkeletonFromBvh(*take.bvh);
  ASSERT_TRUE(s.ok());
  Edit e = Named(EditOp::kSpatialTranslate, "Lower_End", 0.5, {0.3, 0.9});
  e.vector_mm = Eigen::Vector3d(0, 0, 20);
  e.chain_root = "Upper";
  Result<SkeletonEditReport> r = ApplySkeletonEdit(e, *s, Times(take), &*take.bvh);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->chain, (std::vector<std::string>{"Upper", "Lower"}));
  const Take out = RoundTrip(take);
  const Eigen::Vector3d at_time = before.tracks[3].positions_mm.row(50).transpose() + e.vector_mm;
  CheckReach(before, out, {3, 4, 5, 6, 7, 8}, e.range, 50, at_time, 3);
  Result<PiecewiseBezier1> f = PositionalDisplacement(1.0 / 3.0);
  ASSERT_TRUE(f.ok());
  for (int64_t k = 31; k < 90; ++k) {
    const double w = f->Evaluate((out.Time(k) - 0.3) / 0.6) / f->Evaluate(1.0 / 3.0);
    const Eigen::Vector3d goal = before.tracks[3].positions_mm.row(k).transpose() + w * e.vector_mm;
    EXPECT_LT((Eigen::Vector3d(out.tracks[3].positions_mm.row(k)) - goal).norm(), kGoalTolMm) << k;
  }
}

TEST(ReachByIk, AnUnreachableTargetWarnsWithTheDistance) {
  const Eigen::MatrixXd motion = Eigen::MatrixXd::Zero(101, 9);
  Take take = testing::ParseTestBvh(testing::BvhText(Arm(), motion));
  Result<Skeleton> s = SkeletonFromBvh(*take.bvh);
  ASSERT_TRUE(s.ok());
  Edit e = Named(EditOp::kReach, "Lower_End", 0.5, {0.3, 0.7});
  e.vector_mm = Eigen::Vector3d(0, 200, 0);  // 200 mm from Upper; the arm reaches 150
  e.chain_root = "Upper";
  Result<SkeletonEditReport> r = ApplySkeletonEdit(e, *s, Times(take), &*take.bvh);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_NE(r->warnings[0].find("'Lower_End' cannot reach [0, 200, 0] mm at 0.5 s: it stops 50"),
            std::string::npos)
      << r->warnings[0];
  EXPECT_NE(r->warnings[0].find("reaches at most 150 mm"), std::string::npos) << r->warnings[0];
  EXPECT_NEAR(r->goal_miss_at_time_mm, 50.0, 1e-3);
  EXPECT_LT(testing::WorstBoneChangeMm(RoundTrip(take)), kLengthTolMm);
}

TEST(SkeletonEdit, Refusals) {
  const Eigen::MatrixXd motion = Eigen::MatrixXd::Zero(11, 9);
  Take take = testing::ParseTestBvh(testing::BvhText(Arm(), motion));
  Result<Skeleton> s = SkeletonFromBvh(*take.bvh);
  ASSERT_TRUE(s.ok());
  const auto message = [&](const Edit& e) {
    BvhRecord copy = *take.bvh;
    Result<SkeletonEditReport> r = ApplySkeletonEdit(e, *s, Times(take), &copy);
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(copy.motion_text, take.bvh->motion_text);  // nothing changed
    return r.ok() ? std::string() : r.status().message();
  };
  Edit e = Named(EditOp::kReach, "Lower_End", 0.05, {0.02, 0.08});
  e.chain_root = "Nowhere";
  EXPECT_EQ(message(e), "chain_root 'Nowhere' is not a joint of the skeleton");
  e.chain_root = "Lower_End";
  EXPECT_NE(message(e).find("is the joint itself"), std::string::npos);
  e.markers = {"Upper"};
  e.chain_root = "Lower";
  EXPECT_EQ(message(e),
            "inverse kinematics: chain_root 'Lower' is not above 'Upper' (above it: Root)");
  e.markers = {"Upper", "Lower"};
  EXPECT_NE(message(e).find("names 2 joints: name one joint"), std::string::npos);
  Edit rotate = Named(EditOp::kRotate, "Lower", 0.05, {0.02, 0.08});
  rotate.angle_deg = 10;
  EXPECT_EQ(message(rotate), "axis [0, 0, 0] has no direction");
  rotate.axis = Eigen::Vector3d(0, 0, 1);
  rotate.markers = {"Lower_End"};
  EXPECT_EQ(message(rotate), "joint 'Lower_End' has no rotation channels to turn");
  EXPECT_EQ(CheckSkeletonEdit(rotate, *s).message(), message(rotate));
  Edit marker = Named(EditOp::kTimeScale, "Lower", 0.05, {0.02, 0.08});
  EXPECT_NE(message(marker).find("is not an edit of a skeleton's rotations"), std::string::npos);
}

// A joint with only a Z rotation channel: a turn about z is written, one about x refused.
TEST(Rotate, AJointWithFewerChannelsTakesOnlyTurnsItCanHold) {
  std::vector<TestJoint> joints = Arm();
  joints[2].rotations = "Z";
  const Eigen::MatrixXd motion = Eigen::MatrixXd::Zero(11, 7);
  Take take = testing::ParseTestBvh(testing::BvhText(joints, motion));
  Result<Skeleton> s = SkeletonFromBvh(*take.bvh);
  ASSERT_TRUE(s.ok());
  Edit e = Named(EditOp::kRotate, "Lower", 0.05, {0.02, 0.08});
  e.axis = Eigen::Vector3d(0, 0, 1);
  e.angle_deg = 30;
  EXPECT_TRUE(ApplySkeletonEdit(e, *s, Times(take), &*take.bvh).ok());
  e.axis = Eigen::Vector3d(1, 0, 0);
  Result<SkeletonEditReport> r = ApplySkeletonEdit(e, *s, Times(take), &*take.bvh);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("joint 'Lower' has rotation channels for Z only"),
            std::string::npos)
      << r.status().message();
}

TEST(SkeletonEditOptions, ValidateNamesTheField) {
  testing::ExpectEachRejectedByName<SkeletonEditOptions>({
      {[](SkeletonEditOptions* o) { o->zero_change = -1; }, "zero_change"},
      {[](SkeletonEditOptions* o) { o->reach_tolerance_mm = 0; }, "reach_tolerance_mm"},
      {[](SkeletonEditOptions* o) { o->ik.regularization_weight = -1; }, "regularization_weight"},
      {[](SkeletonEditOptions* o) { o->ik.continuity_weight = -1; }, "continuity_weight"},
      {[](SkeletonEditOptions* o) { o->ik.goal_tolerance_mm = 0; }, "goal_tolerance_mm"},
      {[](SkeletonEditOptions* o) { o->ik.max_iterations = 0; }, "max_iterations"},
  });
  // ApplySkeletonEdit checks them first.
  const Eigen::MatrixXd motion = Eigen::MatrixXd::Zero(11, 9);
  Take take = testing::ParseTestBvh(testing::BvhText(Arm(), motion));
  Result<Skeleton> s = SkeletonFromBvh(*take.bvh);
  ASSERT_TRUE(s.ok());
  SkeletonEditOptions bad;
  bad.zero_change = -1;
  Result<SkeletonEditReport> r = ApplySkeletonEdit(
      Named(EditOp::kRotate, "Lower", 0.05, {0.02, 0.08}), *s, Times(take), &*take.bvh, bad);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("zero_change"), std::string::npos);
}

}  // namespace
}  // namespace mocap
