#include "mocap/curve/piecewise_bezier.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace mocap {
namespace {

PiecewiseBezier1 RandomCurve1(testing::Rng& rng, std::vector<double> knots) {
  std::vector<Bezier1> segments(knots.size() - 1);
  double start = rng.Uniform(-1, 1);
  for (auto& s : segments) {
    s.b = {start, rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1)};
    start = s.b[3];
  }
  return PiecewiseBezier1(std::move(knots), std::move(segments));
}

TEST(PiecewiseBezier, LocatesSegmentsAndClampsOutside) {
  testing::Rng rng(4);
  const PiecewiseBezier1 c = RandomCurve1(rng, {0.0, 0.5, 2.0, 2.25});
  EXPECT_EQ(c.Locate(-1.0), 0);
  EXPECT_EQ(c.Locate(0.0), 0);
  EXPECT_EQ(c.Locate(0.49), 0);
  EXPECT_EQ(c.Locate(0.5), 1);
  EXPECT_EQ(c.Locate(2.2), 2);
  EXPECT_EQ(c.Locate(2.25), 2);
  EXPECT_EQ(c.Locate(9.0), 2);
  for (int hint = -1; hint < 4; ++hint) {
    for (double x : {-1.0, 0.0, 0.3, 0.5, 1.0, 2.0, 2.1, 2.25, 3.0}) {
      EXPECT_EQ(c.Locate(x, hint), c.Locate(x)) << x << " hint " << hint;
    }
  }
  EXPECT_DOUBLE_EQ(c.Evaluate(-5.0), c.segment(0).b[0]);
  EXPECT_DOUBLE_EQ(c.Evaluate(5.0), c.segment(2).b[3]);
}

TEST(PiecewiseBezier, DerivativeIsWithRespectToTheKnotParameter) {
  testing::Rng rng(5);
  const PiecewiseBezier1 c = RandomCurve1(rng, {0.0, 0.1, 0.7, 3.0});
  for (double x : {0.05, 0.3, 0.69, 1.5, 2.9}) {
    const double h = 1e-6;
    EXPECT_NEAR(c.Derivative(x), (c.Evaluate(x + h) - c.Evaluate(x - h)) / (2 * h),
                1e-5 * (1 + std::abs(c.Derivative(x))));
    EXPECT_NEAR(c.SecondDerivative(x), (c.Derivative(x + h) - c.Derivative(x - h)) / (2 * h),
                1e-4 * (1 + std::abs(c.SecondDerivative(x))));
  }
}

TEST(PiecewiseBezier, RejectsBadKnots) {
  std::vector<Bezier1> two(2);
  EXPECT_FALSE((PiecewiseBezier1::Create({0.0, 1.0}, two)).ok());       // too few knots
  EXPECT_FALSE((PiecewiseBezier1::Create({0.0, 1.0, 1.0}, two)).ok());  // not increasing
  EXPECT_FALSE((PiecewiseBezier1::Create({0.0, NAN, 2.0}, two)).ok());  // not finite
  EXPECT_FALSE((PiecewiseBezier1::Create({}, {})).ok());                // empty
  EXPECT_TRUE((PiecewiseBezier1::Create({0.0, 1.0, 2.0}, two)).ok());
  EXPECT_NE(PiecewiseBezier1::Create({0.0, 2.0, 1.0}, two).status().message().find("knot 2"),
            std::string::npos);
}

TEST(PiecewiseBezier, RefinementLeavesTheCurveUnchanged) {
  testing::Rng rng(6);
  const PiecewiseBezier3 c = testing::RandomCurve(rng, 5);
  std::vector<double> extra;
  for (int i = 0; i < 20; ++i) extra.push_back(rng.Uniform(-0.5, 5.5));
  extra.push_back(2.0);       // an existing knot: ignored
  extra.push_back(extra[3]);  // a duplicate: ignored
  const PiecewiseBezier3 r = c.Refined(extra);
  EXPECT_GT(r.SegmentCount(), c.SegmentCount() + 10);
  EXPECT_LE(r.SegmentCount(), c.SegmentCount() + 20);
  for (double x = 0; x <= 5.0; x += 0.01) {
    EXPECT_LT((r.Evaluate(x) - c.Evaluate(x)).norm(), 1e-9) << x;
  }
  // Every original knot is kept.
  for (double k : c.knots())
    EXPECT_NE(std::find(r.knots().begin(), r.knots().end(), k), r.knots().end());
}

TEST(PiecewiseBezier, AdditionOnDifferentKnotsEqualsPointwiseSum) {
  testing::Rng rng(7);
  const PiecewiseBezier1 a = RandomCurve1(rng, {0.0, 0.3, 1.0, 2.0});
  const PiecewiseBezier1 b = RandomCurve1(rng, {0.0, 0.5, 1.0, 1.7, 1.9, 2.0});
  Result<PiecewiseBezier1> sum = Add(a, b);
  ASSERT_TRUE(sum.ok()) << sum.status().ToString();
  EXPECT_EQ(sum->SegmentCount(), 6);  // knots 0, .3, .5, 1, 1.7, 1.9, 2
  for (double x = 0; x <= 2.0; x += 0.001) {
    EXPECT_NEAR(sum->Evaluate(x), a.Evaluate(x) + b.Evaluate(x), 1e-12) << x;
  }
  const PiecewiseBezier1 other = RandomCurve1(rng, {0.0, 3.0});
  EXPECT_FALSE(Add(a, other).ok());
}

TEST(PiecewiseBezier, ContinuityJumpsMeasureBrokenJoins) {
  std::vector<Bezier1> s = {Bezier1{{0, 1, 2, 3}}, Bezier1{{3, 4, 5, 6}}};
  PiecewiseBezier1 c1(s);
  EXPECT_DOUBLE_EQ(c1.ContinuityJumps().first, 0.0);
  EXPECT_DOUBLE_EQ(c1.ContinuityJumps().second, 0.0);
  s[1].b[1] = 5;  // slope 6 instead of 3 after the join
  PiecewiseBezier1 c2(s);
  EXPECT_DOUBLE_EQ(c2.ContinuityJumps().second, 3.0);
}

}  // namespace
}  // namespace mocap
