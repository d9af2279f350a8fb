// Displacement functions (the paper's section 4): every condition holds to rounding, the
// shapes do what their parameters say, and bad parameters are refused with a reason.
#include "mocap/edit/displacement.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mocap {
namespace {

double D1(const PiecewiseBezier1& f, double x) { return f.Derivative(x); }
double D2(const PiecewiseBezier1& f, double x) { return f.SecondDerivative(x); }

// The largest jump of F'' at interior knots.
double SecondDerivativeJump(const PiecewiseBezier1& f) {
  double jump = 0;
  for (int i = 0; i + 1 < f.SegmentCount(); ++i) {
    const double a = f.segment(i).SecondDerivative(1.0) / std::pow(f.SegmentWidth(i), 2);
    const double b = f.segment(i + 1).SecondDerivative(0.0) / std::pow(f.SegmentWidth(i + 1), 2);
    jump = std::max(jump, std::abs(a - b));
  }
  return jump;
}

TEST(PositionalDisplacement, MeetsItsConditionsForEveryPeakAndContinuity) {
  for (double x : {0.1, 0.3, 0.5, 0.77}) {
    for (Continuity c : {Continuity::kC1, Continuity::kC2}) {
      const PiecewiseBezier1 f = PositionalDisplacement(x, {}, c).value();
      EXPECT_NEAR(f.Evaluate(0.0), 0.0, 1e-12);
      EXPECT_NEAR(f.Evaluate(1.0), 0.0, 1e-12);
      EXPECT_NEAR(D1(f, 0.0), 0.0, 1e-9);
      EXPECT_NEAR(D1(f, 1.0), 0.0, 1e-9);
      EXPECT_NEAR(f.Evaluate(x), 1.0, 1e-12);
      EXPECT_NEAR(D1(f, x), 0.0, 1e-9);
      const auto [value_jump, slope_jump] = f.ContinuityJumps();
      EXPECT_LT(value_jump, 1e-12);
      EXPECT_LT(slope_jump, 1e-8);
      if (c == Continuity::kC2) {
        EXPECT_NEAR(D2(f, 0.0), 0.0, 1e-7);
        EXPECT_NEAR(D2(f, 1.0), 0.0, 1e-7);
        EXPECT_LT(SecondDerivativeJump(f), 1e-6);
      }
      for (int i = 0; i <= 1000; ++i) {
        const double v = f.Evaluate(i / 1000.0);
        ASSERT_GE(v, -1e-12);
        ASSERT_LE(v, 1.0 + 1e-12);
      }
    }
  }
}

TEST(PositionalDisplacement, DefaultShapeIsTheSmoothstepOnEachSide) {
  const double x = 0.4;
  const PiecewiseBezier1 f = PositionalDisplacement(x).value();
  for (int i = 0; i <= 100; ++i) {
    const double u = i / 100.0;
    EXPECT_NEAR(f.Evaluate(u * x), 3 * u * u - 2 * u * u * u, 1e-12);
    EXPECT_NEAR(f.Evaluate(x + u * (1 - x)), 1 - (3 * u * u - 2 * u * u * u), 1e-12);
  }
}

TEST(PositionalDisplacement, ShapeParametersActAsDocumented) {
  // k: a plateau at 1 around the peak, over k/2 of each half-range.
  const PiecewiseBezier1 wide = PositionalDisplacement(0.5, {0.6, 0.5, 0.5}).value();
  for (double u = 0.35; u <= 0.65; u += 0.01) EXPECT_NEAR(wide.Evaluate(u), 1.0, 1e-12) << u;
  EXPECT_LT(wide.Evaluate(0.3), 1.0 - 1e-3);
  // b1, b2: the value half-way to the peak.
  const PiecewiseBezier1 late = PositionalDisplacement(0.5, {0.0, 0.3, 0.7}).value();
  EXPECT_NEAR(late.Evaluate(0.25), 0.3, 1e-12);
  EXPECT_NEAR(late.Evaluate(0.75), 0.7, 1e-12);
  // Refusals, each with its reason.
  EXPECT_FALSE(PositionalDisplacement(0.0).ok());
  EXPECT_FALSE(PositionalDisplacement(1.0).ok());
  EXPECT_FALSE(PositionalDisplacement(0.5, {1.5, 0.5, 0.5}).ok());
  const Result<PiecewiseBezier1> overshoot = PositionalDisplacement(0.5, {0.0, 0.98, 0.5});
  ASSERT_FALSE(overshoot.ok());
  EXPECT_NE(overshoot.status().message().find("leave [0, 1]"), std::string::npos);
}

TEST(VelocityDisplacement, ChangesTheSlopeAtThePeakOnly) {
  for (double x : {0.2, 0.5, 0.9}) {
    for (Continuity c : {Continuity::kC1, Continuity::kC2}) {
      const PiecewiseBezier1 g = VelocityDisplacement(x, c).value();
      EXPECT_NEAR(g.Evaluate(x), 0.0, 1e-12);
      EXPECT_NEAR(D1(g, x), 1.0, 1e-9);
      for (double e : {0.0, 1.0}) {
        EXPECT_NEAR(g.Evaluate(e), 0.0, 1e-12);
        EXPECT_NEAR(D1(g, e), 0.0, 1e-9);
        if (c == Continuity::kC2) EXPECT_NEAR(D2(g, e), 0.0, 1e-6);
      }
      EXPECT_LT(g.ContinuityJumps().second, 1e-8);
    }
  }
}

TEST(EndCorrection, HasTheRequiredEndsAndIsZeroInBetween) {
  for (double k : {0.1, 0.25, 0.5}) {
    const PiecewiseBezier1 f = EndCorrection(2.0, -3.0, 5.0, 7.0, k, Continuity::kC2).value();
    EXPECT_NEAR(f.Evaluate(0.0), 0.0, 1e-12);
    EXPECT_NEAR(f.Evaluate(1.0), 0.0, 1e-12);
    EXPECT_NEAR(D1(f, 0.0), 2.0, 1e-8);
    EXPECT_NEAR(D1(f, 1.0), -3.0, 1e-8);
    EXPECT_NEAR(D2(f, 0.0), 5.0, 1e-6);
    EXPECT_NEAR(D2(f, 1.0), 7.0, 1e-6);
    EXPECT_LT(SecondDerivativeJump(f), 1e-5);
    for (double u = k; u <= 1.0 - k; u += 0.01) EXPECT_NEAR(f.Evaluate(u), 0.0, 1e-12) << u;
  }
  EXPECT_FALSE(EndCorrection(1, 1, 0, 0, 0.0).ok());
  EXPECT_FALSE(EndCorrection(1, 1, 0, 0, 0.6).ok());
}

}  // namespace
}  // namespace mocap
