#include "mocap/curve/bezier.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace mocap {
namespace {

constexpr double kExact = 1e-12;

Bezier3 Parabola() {
  // (t, t^2, 0): the quadratic (0,0), (1/2,0), (1,1) raised to degree 3.
  return Bezier3{{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1.0 / 3, 0, 0),
                  Eigen::Vector3d(2.0 / 3, 1.0 / 3, 0), Eigen::Vector3d(1, 1, 0)}};
}

TEST(CubicBezier, EvaluatesHandDerivedParabola) {
  const Bezier3 b = Parabola();
  for (double t : {0.0, 0.1, 0.25, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR((b.Evaluate(t) - Eigen::Vector3d(t, t * t, 0)).norm(), 0.0, kExact) << t;
    EXPECT_NEAR((b.Derivative(t) - Eigen::Vector3d(1, 2 * t, 0)).norm(), 0.0, kExact) << t;
    EXPECT_NEAR((b.SecondDerivative(t) - Eigen::Vector3d(0, 2, 0)).norm(), 0.0, kExact) << t;
  }
}

TEST(CubicBezier, OneDimensionalValues) {
  const Bezier1 b{{0.0, 1.0, 1.0, 0.0}};  // 3 t (1 - t)
  EXPECT_DOUBLE_EQ(b.Evaluate(0.5), 0.75);
  EXPECT_DOUBLE_EQ(b.Derivative(0.5), 0.0);
  EXPECT_DOUBLE_EQ(b.Derivative(0.0), 3.0);
  EXPECT_DOUBLE_EQ(b.SecondDerivative(0.3), -6.0);
}

TEST(CubicBezier, DerivativesMatchFiniteDifferences) {
  testing::Rng rng(1);
  for (int trial = 0; trial < 100; ++trial) {
    Bezier3 b;
    for (auto& p : b.b) p = rng.Point(100);
    const double t = rng.Uniform(0.01, 0.99), h = 1e-5;
    const Eigen::Vector3d fd1 = (b.Evaluate(t + h) - b.Evaluate(t - h)) / (2 * h);
    const Eigen::Vector3d fd2 = (b.Derivative(t + h) - b.Derivative(t - h)) / (2 * h);
    EXPECT_LT((fd1 - b.Derivative(t)).norm(), 1e-6 * (1 + b.Derivative(t).norm()));
    EXPECT_LT((fd2 - b.SecondDerivative(t)).norm(), 1e-6 * (1 + b.SecondDerivative(t).norm()));
  }
}

TEST(CubicBezier, SplitAndRestrictLeaveTheCurveUnchanged) {
  testing::Rng rng(2);
  for (int trial = 0; trial < 100; ++trial) {
    Bezier3 b;
    for (auto& p : b.b) p = rng.Point(100);
    const double c = rng.Uniform(0.05, 0.95);
    const auto [left, right] = b.Split(c);
    const double t0 = rng.Uniform(0.0, 0.5), t1 = rng.Uniform(0.5, 1.0);
    const Bezier3 part = b.Restrict(t0, t1);
    for (double x = 0; x <= 1.0; x += 0.125) {
      EXPECT_LT((left.Evaluate(x) - b.Evaluate(c * x)).norm(), 1e-10);
      EXPECT_LT((right.Evaluate(x) - b.Evaluate(c + (1 - c) * x)).norm(), 1e-10);
      EXPECT_LT((part.Evaluate(x) - b.Evaluate(t0 + (t1 - t0) * x)).norm(), 1e-10);
    }
  }
}

TEST(CubicBezier, SumOfControlPointsIsPointwiseSum) {
  testing::Rng rng(3);
  Bezier3 a, b;
  for (auto& p : a.b) p = rng.Point(100);
  for (auto& p : b.b) p = rng.Point(100);
  const Bezier3 sum = a + b * 2.0;
  for (double t = 0; t <= 1.0; t += 0.1) {
    EXPECT_LT((sum.Evaluate(t) - (a.Evaluate(t) + 2.0 * b.Evaluate(t))).norm(), 1e-11);
  }
}

}  // namespace
}  // namespace mocap
