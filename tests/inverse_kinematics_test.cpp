// Inverse kinematics (skeleton/inverse_kinematics.h): the default chain rule, the chain's
// refusals, a two-bone planar chain against its closed-form solution, and seeded random
// chains reaching random reachable goals (goal to 1e-9 mm, bones rigid, rotations moved
// only on the chain).
#include "mocap/skeleton/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mocap/skeleton/forward_kinematics.h"
#include "mocap/skeleton/pose.h"
#include "mocap/skeleton/skeleton.h"
#include "portable_random.h"
#include "skeleton_test_util.h"

namespace mocap {
namespace {

using testing::TestJoint;

constexpr double kPi = 3.14159265358979323846;
constexpr double kGoalTolMm = 1e-9;
constexpr double kAngleTolDeg = 1e-6;

Skeleton SkeletonOf(const std::vector<TestJoint>& joints, Take* take) {
  Eigen::Index channels = 0;
  for (const TestJoint& j : joints)
    channels += static_cast<Eigen::Index>(j.rotations.size()) + (j.parent < 0 ? 3 : 0);
  *take = testing::ParseTestBvh(testing::BvhText(joints, Eigen::MatrixXd::Zero(1, channels)));
  Result<Skeleton> s = SkeletonFromBvh(*take->bvh);
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  return s.ok() ? *s : Skeleton{};
}

// A body: a pelvis with two legs (hip, knee, ankle, toe) and a spine to a shoulder and arm.
std::vector<TestJoint> Body() {
  return {{"Hips", -1},
          {"LeftHip", 0, {100, -50, 0}},
          {"LeftKnee", 1, {0, -400, 0}},
          {"LeftAnkle", 2, {0, -400, 0}},
          {"LeftAnkle_End", 3, {0, -50, 120}, "", true},
          {"RightHip", 0, {-100, -50, 0}},
          {"RightKnee", 5, {0, -400, 0}},
          {"RightAnkle", 6, {0, -400, 0}},
          {"Spine", 0, {0, 100, 0}},
          {"Chest", 8, {0, 250, 0}},
          {"LeftShoulder", 9, {150, 150, 0}},
          {"LeftElbow", 10, {280, 0, 0}, "ZY"},
          {"LeftWrist", 11, {250, 0, 0}},
          {"Neck", 9, {0, 100, 0}}};
}

TEST(DefaultChainRoot, StopsBelowTheBranchPoint) {
  Take take;
  const Skeleton s = SkeletonOf(Body(), &take);
  const auto root_of = [&](const char* name) {
    const int r = DefaultChainRoot(s, s.Find(name));
    return r < 0 ? std::string("-") : s.joints[static_cast<size_t>(r)].name;
  };
  EXPECT_EQ(root_of("LeftAnkle"), "LeftHip");  // Hips has three children: the limb starts below
  EXPECT_EQ(root_of("LeftAnkle_End"), "LeftHip");
  EXPECT_EQ(root_of("LeftKnee"), "LeftHip");
  EXPECT_EQ(root_of("RightAnkle"), "RightHip");
  EXPECT_EQ(root_of("LeftWrist"), "LeftShoulder");  // not the spine: Spine has one child, but
  EXPECT_EQ(root_of("Chest"), "Spine");             // the walk stops at Hips' child
  EXPECT_EQ(root_of("Hips"), "-");
  // CMU's hierarchy: a zero-offset joint at the branch point (LHipJoint) carries the pelvis
  // bone to the socket; the limb starts below it, unless it is the moved joint's parent.
  const std::vector<TestJoint> cmu = {{"Hips", -1},
                                      {"LHipJoint", 0, {0, 0, 0}},
                                      {"LeftHip", 1, {70, -90, 40}},
                                      {"LeftKnee", 2, {140, -390, 0}},
                                      {"LeftAnkle", 3, {130, -370, 0}},
                                      {"RHipJoint", 0, {0, 0, 0}},
                                      {"RightHip", 5, {-70, -90, 40}}};
  Take cmu_take;
  const Skeleton c = SkeletonOf(cmu, &cmu_take);
  const auto cmu_root = [&](const char* name) {
    return c.joints[static_cast<size_t>(DefaultChainRoot(c, c.Find(name)))].name;
  };
  EXPECT_EQ(cmu_root("LeftAnkle"), "LeftHip");
  EXPECT_EQ(cmu_root("LeftKnee"), "LeftHip");
  EXPECT_EQ(cmu_root("LeftHip"), "LHipJoint");
}

TEST(ChainFrom, RefusesWhatItCannotSolve) {
  Take take;
  const Skeleton s = SkeletonOf(Body(), &take);
  Result<IkChain> chain = ChainFrom(s, s.Find("LeftHip"), s.Find("LeftAnkle"));
  ASSERT_TRUE(chain.ok()) << chain.status().ToString();
  EXPECT_EQ(ChainNames(s, *chain), (std::vector<std::string>{"LeftHip", "LeftKnee"}));
  EXPECT_DOUBLE_EQ(ChainReachMm(s, *chain), 800.0);
  Result<IkChain> apart = ChainFrom(s, s.Find("RightHip"), s.Find("LeftAnkle"));
  ASSERT_FALSE(apart.ok());
  EXPECT_EQ(apart.status().message(),
            "inverse kinematics: chain_root 'RightHip' is not above 'LeftAnkle' (above it: "
            "LeftKnee, LeftHip, Hips)");
  Result<IkChain> self = ChainFrom(s, s.Find("LeftAnkle"), s.Find("LeftAnkle"));
  ASSERT_FALSE(self.ok());
  EXPECT_NE(self.status().message().find("is the joint itself"), std::string::npos);
  Result<IkChain> two = ChainFrom(s, s.Find("LeftShoulder"), s.Find("LeftWrist"));
  ASSERT_FALSE(two.ok());
  EXPECT_NE(two.status().message().find("joint 'LeftElbow' in the chain from 'LeftShoulder' to "
                                        "'LeftWrist' has rotation channels for ZY only"),
            std::string::npos)
      << two.status().message();
}

// A root that does not turn, then two bones along x from the origin, L1 = 300 and L2 = 200 mm,
// each turning about ZYX.
std::vector<TestJoint> TwoBonesInThePlane() {
  return {{"Root", -1, {0, 0, 0}, ""},
          {"Upper", 0, {0, 0, 0}},
          {"Lower", 1, {300, 0, 0}},
          {"Lower_End", 2, {200, 0, 0}, "", true}};
}

// Two bones in the xy plane from the origin, L1 = 300 and L2 = 200 mm, the captured pose
// bent by 20 and 30 degrees about z: the goal (350, 150, 0) has the closed-form solution
// cos θ2 = (d² - L1² - L2²) / (2 L1 L2), θ1 = atan2(y, x) - atan2(L2 sin θ2, L1 + L2 cos θ2)
// (the elbow bent the captured way). The nearest solution to a planar pose is planar, so
// the solve must find these angles about z.
TEST(SolveIk, TwoBonePlanarChainMatchesTheClosedForm) {
  const std::vector<TestJoint> joints = TwoBonesInThePlane();
  Take take;
  const Skeleton s = SkeletonOf(joints, &take);
  Eigen::VectorXd row = Eigen::VectorXd::Zero(9);
  row[3] = 20.0;  // Upper's Z rotation
  row[6] = 30.0;  // Lower's
  const Pose captured = PoseFromChannels(s, row);
  Result<IkChain> chain = ChainFrom(s, s.Find("Upper"), s.Find(s.joints.back().name));
  ASSERT_TRUE(chain.ok());
  const Eigen::Vector3d goal(350, 150, 0);
  Result<IkSolution> solved = SolveIk(s, *chain, captured, captured, goal);
  ASSERT_TRUE(solved.ok()) << solved.status().ToString();
  EXPECT_LT(solved->miss_mm, kGoalTolMm);
  const double l1 = 300, l2 = 200, d2 = goal.squaredNorm();
  const double t2 = std::acos((d2 - l1 * l1 - l2 * l2) / (2 * l1 * l2));
  const double t1 =
      std::atan2(goal.y(), goal.x()) - std::atan2(l2 * std::sin(t2), l1 + l2 * std::cos(t2));
  const auto z_angle_deg = [](const Eigen::Quaterniond& q) {
    const Eigen::AngleAxisd a(q);
    return a.angle() * (a.axis().z() >= 0 ? 1 : -1) * 180 / kPi;
  };
  EXPECT_NEAR(z_angle_deg(solved->pose.rotations[1]), t1 * 180 / kPi, kAngleTolDeg);
  EXPECT_NEAR(z_angle_deg(solved->pose.rotations[2]), t2 * 180 / kPi, kAngleTolDeg);
  for (int j : {1, 2}) {  // turned about z only
    const Eigen::AngleAxisd a(solved->pose.rotations[static_cast<size_t>(j)]);
    EXPECT_NEAR(std::abs(a.axis().z()), 1.0, 1e-9);
  }
  const JointFrames f = ForwardKinematics(s, solved->pose);
  EXPECT_LT((f.positions_mm[3] - goal).norm(), kGoalTolMm);
  EXPECT_NEAR((f.positions_mm[2] - f.positions_mm[1]).norm(), l1, 1e-9);
  EXPECT_NEAR((f.positions_mm[3] - f.positions_mm[2]).norm(), l2, 1e-9);
}

// Seeded random chains of 2 to 5 joints under a random root: a goal made by turning the
// chain's joints at random is reached to 1e-9 mm, every other rotation is untouched.
TEST(SolveIk, RandomChainsReachRandomReachableGoals) {
  std::mt19937_64 rng(20261222);
  const testing::PortableUniform unit(-1.0, 1.0), length(50.0, 400.0), angle(-60.0, 60.0);
  int worst_iterations = 0;
  double worst_miss = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 4;
    std::vector<TestJoint> joints = {{"Root", -1, {0, 0, 0}}};
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d dir(unit(rng), unit(rng), unit(rng));
      joints.push_back({"J" + std::to_string(i), i, dir.normalized() * length(rng)});
    }
    const Eigen::Vector3d dir(unit(rng), unit(rng), unit(rng));
    joints.push_back(
        {"J" + std::to_string(n - 1) + "_End", n, dir.normalized() * length(rng), "", true});
    Take take;
    const Eigen::Index channels = 6 + 3 * n;
    const Skeleton s = SkeletonOf(joints, &take);
    Eigen::VectorXd row(channels), turned(channels);
    for (Eigen::Index c = 0; c < channels; ++c) row[c] = c < 3 ? 100 * unit(rng) : angle(rng);
    turned = row;
    for (Eigen::Index c = 6; c < channels; ++c) turned[c] += 0.5 * angle(rng);
    const Pose captured = PoseFromChannels(s, row);
    const Eigen::Vector3d goal =
        ForwardKinematics(s, PoseFromChannels(s, turned)).positions_mm.back();
    Result<IkChain> chain = ChainFrom(s, s.Find("J0"), s.Find(s.joints.back().name));
    ASSERT_TRUE(chain.ok()) << chain.status().ToString();
    Result<IkSolution> solved = SolveIk(s, *chain, captured, captured, goal);
    ASSERT_TRUE(solved.ok());
    const JointFrames f = ForwardKinematics(s, solved->pose);
    const double miss = (f.positions_mm.back() - goal).norm();
    EXPECT_LT(miss, kGoalTolMm) << "trial " << trial << ": " << solved->solver_message;
    EXPECT_NEAR(solved->miss_mm, miss, 1e-9);
    EXPECT_EQ(solved->pose.rotations[0].coeffs(), captured.rotations[0].coeffs());
    worst_miss = std::max(worst_miss, miss);
    worst_iterations = std::max(worst_iterations, solved->iterations);
  }
  std::cout << "40 random chains: worst miss " << worst_miss << " mm, at most " << worst_iterations
            << " iterations\n";
}

// Out of reach: the end stops as close as it can (the chain straight towards the goal).
TEST(SolveIk, AnUnreachableGoalIsMissedByTheShortfall) {
  const std::vector<TestJoint> joints = TwoBonesInThePlane();
  Take take;
  const Skeleton s = SkeletonOf(joints, &take);
  Eigen::VectorXd row = Eigen::VectorXd::Zero(9);
  row[6] = 30.0;
  const Pose captured = PoseFromChannels(s, row);
  Result<IkChain> chain = ChainFrom(s, s.Find("Upper"), s.Find(s.joints.back().name));
  ASSERT_TRUE(chain.ok());
  Result<IkSolution> solved = SolveIk(s, *chain, captured, captured, Eigen::Vector3d(0, 600, 0));
  ASSERT_TRUE(solved.ok());
  EXPECT_NEAR(solved->miss_mm, 100.0, 1e-3);
}

TEST(IkOptions, ValidateNamesTheField) {
  EXPECT_TRUE(IkOptions{}.Validate().ok());
  IkOptions o;
  o.regularization_weight = 0;
  EXPECT_NE(o.Validate().message().find("regularization_weight"), std::string::npos);
  o = {};
  o.goal_tolerance_mm = -1;
  EXPECT_NE(o.Validate().message().find("goal_tolerance_mm"), std::string::npos);
  o = {};
  o.continuity_weight = -1;
  EXPECT_NE(o.Validate().message().find("continuity_weight"), std::string::npos);
  o = {};
  o.max_iterations = 0;
  EXPECT_NE(o.Validate().message().find("max_iterations"), std::string::npos);
}

}  // namespace
}  // namespace mocap
