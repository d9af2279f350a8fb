#include "mocap/motion/motion_graph.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace mocap {
namespace {

TEST(IsNonDecreasing, ExactCases) {
  EXPECT_TRUE(IsNonDecreasing(Bezier1{{0, 1, 2, 3}}));
  EXPECT_TRUE(IsNonDecreasing(Bezier1{{0, 0, 0, 0}}));
  EXPECT_TRUE(IsNonDecreasing(Bezier1{{0, 2, 1, 3}}));  // d = 2, -1, 2: -1 >= -sqrt(4)
  EXPECT_TRUE(IsNonDecreasing(Bezier1{{0, 1, 0, 1}}));  // d = 1, -1, 1: touches zero at t = 1/2
  EXPECT_FALSE(IsNonDecreasing(Bezier1{{0, 1, -0.01, 1}}));  // d1 just below -sqrt(d0 d2)
  EXPECT_FALSE(IsNonDecreasing(Bezier1{{0, -1e-9, 1, 2}}));  // starts downwards
  EXPECT_FALSE(IsNonDecreasing(Bezier1{{0, 1, 3, 2.9}}));    // ends downwards
}

TEST(IsNonDecreasing, AgreesWithDenseSampling) {
  testing::Rng rng(12);
  for (int trial = 0; trial < 2000; ++trial) {
    const Bezier1 b{{0, rng.Uniform(-1, 2), rng.Uniform(-1, 2), rng.Uniform(-0.5, 2)}};
    double min_slope = 1e300;
    for (int i = 0; i <= 4000; ++i) min_slope = std::min(min_slope, b.Derivative(i / 4000.0));
    if (min_slope > 1e-6) EXPECT_TRUE(IsNonDecreasing(b));
    if (min_slope < -1e-6) EXPECT_FALSE(IsNonDecreasing(b));
  }
}

TEST(MotionGraph, FromSamplesInterpolatesAndNeverDecreases) {
  testing::Rng rng(13);
  std::vector<double> s = {0};
  for (int i = 1; i < 300; ++i) {
    // Bursts, stops (flat stretches) and sudden starts: the hard cases for monotonicity.
    const double r = rng.Uniform();
    s.push_back(s.back() + (r < 0.3 ? 0.0 : r < 0.9 ? rng.Uniform(0, 5) : rng.Uniform(50, 200)));
  }
  Result<MotionGraph> g = MotionGraph::FromFrameSamples(0.5, 120.0, s);
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_DOUBLE_EQ(g->StartTime(), 0.5);
  EXPECT_NEAR(g->EndTime(), 0.5 + 299 / 120.0, 1e-12);
  for (size_t i = 0; i < s.size(); ++i) EXPECT_DOUBLE_EQ(g->Distance(0.5 + i / 120.0), s[i]);
  double previous = -1;
  for (double t = g->StartTime(); t <= g->EndTime(); t += 1e-4) {
    const double d = g->Distance(t);
    EXPECT_GE(d, previous) << t;
    EXPECT_GE(g->Velocity(t), -1e-9) << t;
    previous = d;
  }
  const auto [value_jump, slope_jump] = g->curve().ContinuityJumps();
  EXPECT_EQ(value_jump, 0.0);
  EXPECT_LT(slope_jump, 1e-9);  // C1
}

TEST(MotionGraph, LinearSamplesGiveConstantVelocity) {
  std::vector<double> s;
  for (int i = 0; i < 50; ++i) s.push_back(13.0 * i);  // 13 mm per frame at 100 Hz = 1300 mm/s
  Result<MotionGraph> g = MotionGraph::FromFrameSamples(0.0, 100.0, s);
  ASSERT_TRUE(g.ok());
  for (double t = 0; t <= 0.49; t += 0.0123) {
    EXPECT_NEAR(g->Velocity(t), 1300.0, 1e-9);
    EXPECT_NEAR(g->Distance(t), 1300.0 * t, 1e-10);
    EXPECT_NEAR(g->Acceleration(t), 0.0, 1e-6);
  }
  EXPECT_EQ(g->Velocity(-1.0), 0.0);
  EXPECT_EQ(g->Distance(5.0), s.back());
}

TEST(MotionGraph, CursorMatchesDirectEvaluation) {
  testing::Rng rng(14);
  std::vector<double> s = {0};
  for (int i = 1; i < 100; ++i) s.push_back(s.back() + rng.Uniform(0, 10));
  const MotionGraph g = MotionGraph::FromFrameSamples(0.0, 60.0, s).value();
  MotionGraph::Cursor cursor;
  for (int i = 0; i < 1000; ++i) {
    const double t = rng.Uniform(-0.1, 1.8);
    EXPECT_EQ(g.Distance(t, &cursor), g.Distance(t));
  }
}

TEST(MotionGraph, RefusesToRunBackwards) {
  Result<MotionGraph> g = MotionGraph::FromFrameSamples(0.0, 100.0, {0, 1, 2, 1.5, 3});
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.status().message().find("sample 3"), std::string::npos) << g.status().message();
  EXPECT_NE(g.status().message().find("backwards"), std::string::npos);
  Result<MotionGraph> c =
      MotionGraph::FromCurve(PiecewiseBezier1(std::vector<Bezier1>{Bezier1{{0, 2, -1, 1}}}));
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("segment 0"), std::string::npos);
  EXPECT_FALSE(MotionGraph::FromFrameSamples(0.0, 100.0, {1.0}).ok());
  EXPECT_FALSE(MotionGraph::FromFrameSamples(0.0, 0.0, {1.0, 2.0}).ok());
  EXPECT_FALSE(MotionGraph::FromSamples({0.0, 0.0}, {1.0, 2.0}).ok());
}

// Splitting a segment that is flat at its end can leave its last control point one
// rounding step below the one before (seen on a real take: 3365.3418651996853 then
// ...849). Such a segment is moved onto the nearest non-decreasing control points; a real
// decrease is still refused, and valid segments are kept bit for bit.
TEST(MotionGraph, RoundingDecreasesAreRepairedRealOnesRefused) {
  const Bezier1 valid{{0.0, 1.0, 2.0, 3.0}};
  const Bezier1 rounded{
      {3364.5722078467898, 3364.9651786354161, 3365.3418651996853, 3365.3418651996849}};
  ASSERT_FALSE(IsNonDecreasing(rounded));
  const MotionGraph g =
      MotionGraph::FromCurve(PiecewiseBezier1({0.0, 1.0, 2.0}, {valid, rounded})).value();
  EXPECT_EQ(g.curve().segment(0).b, valid.b);
  const Bezier1& repaired = g.curve().segment(1);
  EXPECT_TRUE(IsNonDecreasing(repaired));
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(repaired.b[static_cast<size_t>(i)], rounded.b[static_cast<size_t>(i)], 1e-12);
  EXPECT_EQ(repaired.b[0], rounded.b[0]);  // the ends, where the neighbours join, unchanged
  EXPECT_EQ(repaired.b[3], rounded.b[3]);
  // An interior dip a rounding step too deep for the end slopes: closed.
  const Bezier1 dip{{0.0, 1.0, 1.0 - 2.0 - 1e-13, 1.0 - 2.0 - 1e-13 + 4.0}};
  ASSERT_FALSE(IsNonDecreasing(dip));
  EXPECT_TRUE(IsNonDecreasing(MotionGraph::FromCurve(PiecewiseBezier1(std::vector<Bezier1>{dip}))
                                  .value()
                                  .curve()
                                  .segment(0)));
  // A decrease of a micrometre is no rounding.
  EXPECT_FALSE(MotionGraph::FromCurve(
                   PiecewiseBezier1(std::vector<Bezier1>{Bezier1{{0.0, 1.0, 2.0, 2.0 - 1e-3}}}))
                   .ok());
}

}  // namespace
}  // namespace mocap
