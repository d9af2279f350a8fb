// Closest points on cubic segments and their helpers: the Bernstein basis and the power
// form evaluate the Bézier segment, the control-polygon bound is never below the true
// length (and exact on a uniformly parameterised line), Newton finds the foot of a point
// lifted off the curve along its normal, never ends further than it started, and the
// control box never claims to be further than the segment.
#include "mocap/curve/closest_point.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace mocap {
namespace {

Bezier3 RandomSegment(testing::Rng& rng) {
  Bezier3 b;
  for (auto& p : b.b) p = rng.Point(300.0);
  return b;
}

// The length of b between u0 and u1 by a dense polyline (from below, converging).
double DenseLength(const Bezier3& b, double u0, double u1) {
  constexpr int kSteps = 20000;
  double length = 0.0;
  Eigen::Vector3d last = b.Evaluate(u0);
  for (int i = 1; i <= kSteps; ++i) {
    const Eigen::Vector3d p = b.Evaluate(u0 + (u1 - u0) * i / kSteps);
    length += (p - last).norm();
    last = p;
  }
  return length;
}

TEST(ClosestPoint, BernsteinAndPowerFormsEvaluateTheSegment) {
  testing::Rng rng(21);
  for (int i = 0; i < 100; ++i) {
    const Bezier3 b = RandomSegment(rng);
    const PowerCubic power(b);
    const double u = rng.Uniform();
    const Eigen::Vector4d beta = CubicBernstein(u);
    EXPECT_NEAR(beta.sum(), 1.0, 1e-15);
    EXPECT_GE(beta.minCoeff(), 0.0);
    const Eigen::Vector3d sum =
        beta[0] * b.b[0] + beta[1] * b.b[1] + beta[2] * b.b[2] + beta[3] * b.b[3];
    EXPECT_LT((sum - b.Evaluate(u)).norm(), 1e-9);
    EXPECT_LT((power.Evaluate(u) - b.Evaluate(u)).norm(), 1e-9);
    EXPECT_LT((power.Derivative(u) - b.Derivative(u)).norm(), 1e-9);
  }
}

TEST(ClosestPoint, ThePolygonBoundIsNeverBelowTheLength) {
  testing::Rng rng(22);
  for (int i = 0; i < 100; ++i) {
    const Bezier3 b = RandomSegment(rng);
    const double u0 = rng.Uniform(), u1 = rng.Uniform();
    const double bound = PieceLengthBound(PowerCubic(b), u0, u1);
    EXPECT_EQ(bound, PieceLengthBound(PowerCubic(b), u1, u0));  // either order
    EXPECT_GE(bound, DenseLength(b, std::min(u0, u1), std::max(u0, u1)) - 1e-9);
  }
  // A line with its control points at thirds: the polygon is the line itself.
  const Bezier3 line{{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 2), Eigen::Vector3d(2, 4, 4),
                      Eigen::Vector3d(3, 6, 6)}};
  EXPECT_NEAR(PieceLengthBound(PowerCubic(line), 0.25, 0.75), 0.5 * 9.0, 1e-12);
}

TEST(ClosestPoint, NewtonFindsTheFootOfAPointOffTheCurve) {
  // Hand case: the line from the origin to (3, 0, 0) at thirds; (1, 2, 0) has its foot at
  // u = 1/3, 2 mm away.
  const Bezier3 line{{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 0, 0),
                      Eigen::Vector3d(3, 0, 0)}};
  double d2 = 0.0;
  EXPECT_NEAR(ProjectOnCubic(PowerCubic(line), Eigen::Vector3d(1, 2, 0), 0.9, &d2), 1.0 / 3.0,
              1e-12);
  EXPECT_NEAR(d2, 4.0, 1e-12);
  // Seeded: a point lifted 0.5 mm off a random curve along its normal plane projects back
  // to the parameter it was lifted from, starting nearby.
  testing::Rng rng(23);
  int checked = 0;
  for (int i = 0; i < 200; ++i) {
    const Bezier3 b = RandomSegment(rng);
    const double u = rng.Uniform(0.1, 0.9);
    const Eigen::Vector3d d1 = b.Derivative(u);
    if (d1.norm() < 50.0) continue;  // a near-cusp has no well-defined foot nearby
    Eigen::Vector3d off = rng.Point(1.0);
    off -= off.dot(d1) / d1.squaredNorm() * d1;
    if (off.norm() < 1e-3) continue;
    off *= 0.5 / off.norm();
    const PowerCubic power(b);
    const double found = ProjectOnCubic(power, b.Evaluate(u) + off, u + 0.002, &d2);
    EXPECT_NEAR(found, u, 1e-7);
    EXPECT_NEAR(std::sqrt(d2), 0.5, 1e-6);
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

TEST(ClosestPoint, NewtonNeverEndsFurtherThanItStarted) {
  testing::Rng rng(24);
  for (int i = 0; i < 500; ++i) {
    const Bezier3 b = RandomSegment(rng);
    const PowerCubic power(b);
    const Eigen::Vector3d p = rng.Point(400.0);
    const double start = rng.Uniform();
    double d2 = 0.0;
    const double u = ProjectOnCubic(power, p, start, &d2);
    EXPECT_GE(u, 0.0);
    EXPECT_LE(u, 1.0);
    EXPECT_NEAR(d2, (b.Evaluate(u) - p).squaredNorm(), 1e-6);
    EXPECT_LE(d2, (power.Evaluate(start) - p).squaredNorm());  // in the form it evaluates
  }
}

TEST(ClosestPoint, TheControlBoxIsNeverFurtherThanTheSegment) {
  testing::Rng rng(25);
  for (int i = 0; i < 200; ++i) {
    const Bezier3 b = RandomSegment(rng);
    const Eigen::Vector3d p = rng.Point(600.0);
    double nearest = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 2000; ++k)
      nearest = std::min(nearest, (b.Evaluate(k / 2000.0) - p).squaredNorm());
    EXPECT_LE(ControlBoxDistance2(b, p), nearest + 1e-9);
  }
  // Inside the box: zero.
  const Bezier3 line{{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(2, 2, 2),
                      Eigen::Vector3d(3, 3, 3)}};
  EXPECT_EQ(ControlBoxDistance2(line, Eigen::Vector3d(1, 2, 0.5)), 0.0);
  EXPECT_EQ(ControlBoxDistance2(line, Eigen::Vector3d(5, 1, 1)), 4.0);
}

}  // namespace
}  // namespace mocap
