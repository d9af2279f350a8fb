// The rotation path on S³: its arc length is the rotation angle (a great circle about a
// fixed axis by theta has A = theta), A⁻¹ inverts A, A agrees with a fine independent
// integration on random spherical curves, and paths that could flip sign are refused.
#include "mocap/skeleton/rotation_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "portable_random.h"
#include "random_motion.h"

namespace mocap {
namespace {

using testing::Ok;
using testing::PortableUniform;

constexpr double kPi = 3.14159265358979323846;
constexpr double kAngleTolerance = 1e-9;  // degrees, for A against an exact angle

Eigen::Vector4d AxisAngle(const Eigen::Vector3d& axis, double angle_deg) {
  const double h = 0.5 * angle_deg * kPi / 180.0;
  const Eigen::Vector3d a = axis.normalized();
  return Eigen::Vector4d(std::cos(h), std::sin(h) * a.x(), std::sin(h) * a.y(),
                         std::sin(h) * a.z());
}

// Segments along the great circle of rotations about `axis`, from 0 to theta_deg, in
// `segments` pieces; handles of `handle` times the chord along the circle's tangents.
PiecewiseBezier4 GreatCircle(const Eigen::Vector3d& axis, double theta_deg, int segments,
                             double handle) {
  std::vector<Bezier4> out;
  auto tangent = [&](double angle_deg) {  // d q / d(half angle)
    const double h = 0.5 * angle_deg * kPi / 180.0;
    const Eigen::Vector3d a = axis.normalized();
    return Eigen::Vector4d(-std::sin(h), std::cos(h) * a.x(), std::cos(h) * a.y(),
                           std::cos(h) * a.z());
  };
  for (int i = 0; i < segments; ++i) {
    const double a0 = theta_deg * i / segments, a1 = theta_deg * (i + 1) / segments;
    const Eigen::Vector4d q0 = AxisAngle(axis, a0), q1 = AxisAngle(axis, a1);
    const double chord = (q1 - q0).norm();
    out.push_back(
        Bezier4{{q0, q0 + handle * chord * tangent(a0), q1 - handle * chord * tangent(a1), q1}});
  }
  return PiecewiseBezier4(std::move(out));
}

TEST(RotationPath, AGreatCircleAboutAFixedAxisTurnsByItsAngle) {
  for (double theta : {1.0, 45.0, 170.0, 359.0, 700.0}) {
    for (int segments : {1, 3, 8}) {
      if (theta / segments >= 180.0) continue;  // one segment stays in a hemisphere
      for (double handle : {0.2, 1.0 / 3.0, 0.5}) {
        const RotationPath path = Ok(RotationPath::Create(
            GreatCircle(Eigen::Vector3d(0.3, -1.0, 0.5), theta, segments, handle)));
        EXPECT_NEAR(path.LengthDeg(), theta, kAngleTolerance)
            << theta << " in " << segments << " handle " << handle;
        EXPECT_LT(path.QuadratureErrorBoundDeg(), kAngleTolerance);
        // Halfway in angle is the rotation by theta / 2 about the axis.
        const Eigen::Vector4d mid = path.UnitQuaternion(path.Inverse(0.5 * theta));
        EXPECT_LT(RotationAngleDeg(mid, AxisAngle(Eigen::Vector3d(0.3, -1.0, 0.5), 0.5 * theta)),
                  1e-7);
      }
    }
  }
}

TEST(RotationPath, RotationAngleIsAccurateNearZeroAndIgnoresTheSign) {
  const Eigen::Vector4d a = AxisAngle(Eigen::Vector3d::UnitX(), 10.0);
  EXPECT_NEAR(RotationAngleDeg(a, AxisAngle(Eigen::Vector3d::UnitX(), 10.0 + 1e-9)), 1e-9, 1e-15);
  EXPECT_NEAR(RotationAngleDeg(a, -AxisAngle(Eigen::Vector3d::UnitX(), 40.0)), 30.0, 1e-12);
  EXPECT_NEAR(RotationAngleDeg(a, AxisAngle(Eigen::Vector3d::UnitX(), 190.0)), 180.0, 1e-12);
}

// A random spherical curve: keys a random walk of rotations, handles random.
PiecewiseBezier4 RandomSphericalCurve(uint64_t seed, int segments) {
  std::mt19937_64 rng(seed);
  const PortableUniform unit(-1.0, 1.0);
  std::vector<Bezier4> out;
  Eigen::Vector4d q = Eigen::Vector4d(1.0, 0.2, -0.3, 0.1).normalized();
  for (int i = 0; i < segments; ++i) {
    const Eigen::Vector3d axis(unit(rng), unit(rng), unit(rng));
    const Eigen::Quaterniond step(Eigen::AngleAxisd(0.9 * (1.0 + unit(rng)), axis.normalized()));
    const Eigen::Vector4d next = ToWxyz(ToQuaternion(q) * step).normalized();
    const Eigen::Vector4d n = q.dot(next) < 0 ? Eigen::Vector4d(-next) : next;
    const Eigen::Vector4d h0(unit(rng), unit(rng), unit(rng), unit(rng));
    const Eigen::Vector4d h1(unit(rng), unit(rng), unit(rng), unit(rng));
    const double chord = (n - q).norm();
    out.push_back(Bezier4{{q, q + 0.3 * chord * (n - q + 0.5 * chord * h0),
                           n - 0.3 * chord * (n - q + 0.5 * chord * h1), n}});
    q = n;
  }
  return PiecewiseBezier4(std::move(out));
}

// Σ of the rotation angles between consecutive points of a fine sampling of the curve.
double ChordSumDeg(const PiecewiseBezier4& c, int per_segment) {
  double sum = 0.0;
  for (const Bezier4& seg : c.segments()) {
    Eigen::Vector4d prev = seg.Evaluate(0.0).normalized();
    for (int k = 1; k <= per_segment; ++k) {
      const Eigen::Vector4d q = seg.Evaluate(double(k) / per_segment).normalized();
      sum += RotationAngleDeg(prev, q);
      prev = q;
    }
  }
  return sum;
}

TEST(RotationPath, OnRandomSphericalCurvesAMatchesAFineIntegrationAndInverts) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const PiecewiseBezier4 curve = RandomSphericalCurve(seed, 5);
    const RotationPath path = Ok(RotationPath::Create(curve));
    // The chord sum converges from below as h²: 200,000 chords per segment leave ~1e-10.
    const double fine = ChordSumDeg(curve, 200000);
    EXPECT_NEAR(path.LengthDeg(), fine, 1e-8 * fine) << seed;
    // A at every knot, against the chord sum of the segments before it.
    double before = 0.0;
    for (int i = 0; i < curve.SegmentCount(); ++i) {
      EXPECT_NEAR(path.AngleDeg(double(i)), before, 1e-8 * fine);
      before += ChordSumDeg(PiecewiseBezier4({curve.segment(i)}), 200000);
    }
    // A⁻¹(A(u)) = u and A(A⁻¹(s)) = s.
    std::mt19937_64 rng(seed);
    const PortableUniform where(0.0, curve.EndKnot());
    for (int k = 0; k < 200; ++k) {
      const double u = where(rng);
      const double s = path.AngleDeg(u);
      EXPECT_NEAR(path.ToCurveParameter(path.Inverse(s)), u, 1e-9) << seed << " u " << u;
      const double s2 = PortableUniform(0.0, path.LengthDeg())(rng);
      EXPECT_NEAR(path.AngleDeg(path.Inverse(s2)), s2, 1e-11) << seed << " s " << s2;
    }
    EXPECT_EQ(path.ToCurveParameter(path.Inverse(-1.0)), 0.0);
    EXPECT_EQ(path.ToCurveParameter(path.Inverse(path.LengthDeg() + 1.0)), curve.EndKnot());
    // The speed is dA/dt: against a central difference.
    for (double u : {0.3, 1.7, 4.2}) {
      const double h = 1e-6;
      const double fd = (path.AngleDeg(u + h) - path.AngleDeg(u - h)) / (2 * h);
      EXPECT_NEAR(path.SpeedDeg(path.ToSegmentParameter(u)), fd, 1e-5 * std::abs(fd));
    }
  }
}

TEST(RotationPath, APathThatRestsHasAFlatA) {
  const Eigen::Vector4d q = AxisAngle(Eigen::Vector3d::UnitZ(), 30.0);
  PiecewiseBezier4 curve = GreatCircle(Eigen::Vector3d::UnitZ(), 30.0, 1, 1.0 / 3.0);
  std::vector<Bezier4> segments = curve.segments();
  segments.push_back(Bezier4{{q, q, q, q}});  // a rest at the end
  const RotationPath path = Ok(RotationPath::Create(PiecewiseBezier4(segments)));
  EXPECT_NEAR(path.LengthDeg(), 30.0, kAngleTolerance);
  EXPECT_EQ(path.AngleDeg(1.5), path.AngleDeg(2.0));
  // The last parameter of the flat stretch.
  EXPECT_EQ(path.ToCurveParameter(path.Inverse(path.LengthDeg())), 2.0);
}

TEST(RotationPath, RefusesSignFlipsAndCurvesThatCouldPassThroughZero) {
  const PiecewiseBezier4 arc = GreatCircle(Eigen::Vector3d::UnitY(), 90.0, 2, 1.0 / 3.0);
  std::vector<Bezier4> flipped = arc.segments();
  flipped[1] = flipped[1] * -1.0;  // the same rotations, the opposite sign
  const Result<RotationPath> f = RotationPath::Create(PiecewiseBezier4(flipped));
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.status().message().find("sign flip"), std::string::npos) << f.status().message();
  EXPECT_NE(f.status().message().find("segment 1"), std::string::npos) << f.status().message();
  // A segment whose keys are nearly antipodal in R⁴ with a handle pointing back.
  const Eigen::Vector4d a(1, 0, 0, 0), b(0, 1, 0, 0);
  const Result<RotationPath> z =
      RotationPath::Create(PiecewiseBezier4({Bezier4{{a, Eigen::Vector4d(-3, 0, 0, 0), b, b}}}));
  ASSERT_FALSE(z.ok());
  EXPECT_NE(z.status().message().find("hemisphere"), std::string::npos) << z.status().message();
  const Result<RotationPath> n =
      RotationPath::Create(PiecewiseBezier4({Bezier4{{2.0 * a, a, b, b}}}));
  ASSERT_FALSE(n.ok());
  EXPECT_NE(n.status().message().find("not a unit quaternion"), std::string::npos);
  RotationPathOptions bad;
  bad.max_depth = 0;
  EXPECT_NE(Ok(RotationPath::Create(arc)).LengthDeg(), 0.0);
  EXPECT_NE(RotationPath::Create(arc, bad).status().message().find("max_depth"), std::string::npos);
}

}  // namespace
}  // namespace mocap
