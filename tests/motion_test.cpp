#include "mocap/motion/motion.h"

#include <gtest/gtest.h>

#include "mocap/motion/resample.h"
#include "test_util.h"

namespace mocap {
namespace {

TEST(Motion, StraightPathGivesStartPlusDirectionTimesS) {
  const Eigen::Vector3d start(100, 200, 300), d(0, 600, 800);  // 1000 mm
  const MotionPath path(PiecewiseBezier3(
      std::vector<Bezier3>{Bezier3{{start, start + d / 3, start + 2 * d / 3, start + d}}}));
  // S: at rest, then 0 -> 1000 mm over 2 s with an ease-in-out Bézier, on knots 0 and 2.
  const MotionGraph graph =
      MotionGraph::FromCurve(PiecewiseBezier1({0.0, 2.0}, {Bezier1{{0, 0, 1000, 1000}}})).value();
  const Motion m = Motion::Create(path, graph).value();
  Motion::Cursor cursor;
  for (double t = 0; t <= 2.0; t += 0.01) {
    const double s = graph.Distance(t);
    const Eigen::Vector3d expected = start + d.normalized() * s;
    EXPECT_LT((m.Position(t) - expected).norm(), 1e-9) << t;
    EXPECT_LT((m.Position(t, &cursor) - expected).norm(), 1e-6) << t;
    EXPECT_LT((m.Velocity(t) - d.normalized() * graph.Velocity(t)).norm(), 1e-9) << t;
  }
}

TEST(Motion, KnownPathParametersAreReproduced) {
  // Sample times t_i carry chosen path parameters u_i; S(t_i) = A(u_i) must put P(t_i) at Q(u_i).
  testing::Rng rng(15);
  const PiecewiseBezier3 q = testing::RandomCurve(rng, 6);
  const MotionPath path(q);
  std::vector<double> u = {0.0}, s;
  while (u.size() < 120) u.push_back(std::min(6.0, u.back() + rng.Uniform(0, 0.1)));
  for (double ui : u) s.push_back(path.arc_length().Length(ui));
  const Motion m =
      Motion::Create(path, MotionGraph::FromFrameSamples(1.0, 50.0, s).value()).value();
  Motion::Cursor cursor;
  for (size_t i = 0; i < u.size(); ++i) {
    const double t = 1.0 + i / 50.0;
    EXPECT_LT((m.Position(t) - q.Evaluate(u[i])).norm(), 1e-9) << i;
    EXPECT_LT((m.Position(t, &cursor) - q.Evaluate(u[i])).norm(), 1e-6) << i;
  }
}

TEST(Motion, VelocityMatchesFiniteDifferences) {
  testing::Rng rng(16);
  const PiecewiseBezier3 q = testing::RandomCurve(rng, 4);
  const MotionPath path(q);
  std::vector<double> s;
  for (int i = 0; i <= 40; ++i) s.push_back(path.Length() * (i / 40.0) * (i / 40.0));
  const Motion m =
      Motion::Create(path, MotionGraph::FromFrameSamples(0.0, 20.0, s).value()).value();
  for (double t = 0.05; t < 1.95; t += 0.0731) {
    const double h = 1e-6;
    const Eigen::Vector3d fd = (m.Position(t + h) - m.Position(t - h)) / (2 * h);
    EXPECT_LT((fd - m.Velocity(t)).norm(), 1e-4 * (1 + fd.norm())) << t;
  }
}

TEST(Motion, RejectsAGraphLongerThanThePath) {
  const Eigen::Vector3d d(10, 0, 0);
  const MotionPath path(PiecewiseBezier3(
      std::vector<Bezier3>{Bezier3{{Eigen::Vector3d::Zero(), d / 3, 2 * d / 3, d}}}));
  Result<Motion> m =
      Motion::Create(path, MotionGraph::FromFrameSamples(0.0, 10.0, {0.0, 5.0, 11.0}).value());
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("10"), std::string::npos);
}

TEST(Resample, FrameGridAndGapsOutsideTheMotion) {
  const FrameTimes f = FrameTimesWithin(0.1, 0.5, 10.0);
  EXPECT_EQ(f.count, 5);
  EXPECT_NEAR(f.first_time_s, 0.1, 1e-15);
  EXPECT_EQ(FrameTimesWithin(0.101, 0.199, 10.0).count, 0);
  EXPECT_EQ(FrameTimesWithin(0.1 + 1e-12, 0.3 - 1e-12, 10.0).count, 3);  // rounding tolerated

  const Eigen::Vector3d d(30, 0, 0);
  const MotionPath path(PiecewiseBezier3(
      std::vector<Bezier3>{Bezier3{{Eigen::Vector3d::Zero(), d / 3, 2 * d / 3, d}}}));
  const Motion m =
      Motion::Create(path, MotionGraph::FromFrameSamples(1.0, 10.0, {0, 10, 20, 30}).value())
          .value();
  const Eigen::MatrixX3d p = Resample(m, FrameTimes{0.8, 10.0, 7});  // 0.8 .. 1.4 s
  EXPECT_TRUE(std::isnan(p(0, 0)));
  EXPECT_TRUE(std::isnan(p(1, 0)));
  EXPECT_NEAR(p(2, 0), 0.0, 1e-9);
  EXPECT_NEAR(p(5, 0), 30.0, 1e-9);
  EXPECT_TRUE(std::isnan(p(6, 0)));
  ResampleOptions exact;
  exact.exact_inverse = true;
  EXPECT_LT(
      (Resample(m, FrameTimes{1.0, 100.0, 31}, exact) - Resample(m, FrameTimes{1.0, 100.0, 31}))
          .cwiseAbs()
          .maxCoeff(),
      1e-6);
}

}  // namespace
}  // namespace mocap
