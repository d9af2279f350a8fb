#include "mocap/curve/arc_length.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace mocap {
namespace {

constexpr double kRelative = 1e-9;  // A(u) accuracy the issue asks for
constexpr double kFastMm = 1e-6;    // table inverse, in mm
const Eigen::Vector3d kO(0, 0, 0);

PiecewiseBezier3 Single(Eigen::Vector3d a, Eigen::Vector3d b, Eigen::Vector3d c,
                        Eigen::Vector3d d) {
  return PiecewiseBezier3(std::vector<Bezier3>{Bezier3{{a, b, c, d}}});
}

// An independent reference: the polyline through `n` points per segment, Richardson-extrapolated
// (chord length converges as h^2).
double PolylineLength(const PiecewiseBezier3& c, int n) {
  auto chord = [&](int m) {
    double sum = 0;
    for (int s = 0; s < c.SegmentCount(); ++s) {
      for (int i = 0; i < m; ++i) {
        sum += (c.segment(s).Evaluate((i + 1.0) / m) -
                c.segment(s).Evaluate(static_cast<double>(i) / m))
                   .norm();
      }
    }
    return sum;
  };
  const double coarse = chord(n), fine = chord(2 * n);
  return fine + (fine - coarse) / 3.0;
}

TEST(ArcLength, StraightLineWithThirdsIsUniform) {
  const Eigen::Vector3d d(30, -40, 120);  // |d| = 130
  const ArcLength a(Single(kO, d / 3, 2 * d / 3, d));
  EXPECT_NEAR(a.TotalLength(), 130.0, 130.0 * 1e-14);
  for (double u : {0.0, 0.1, 0.5, 0.77, 1.0}) {
    EXPECT_NEAR(a.Length(u), 130.0 * u, 1e-12);
    EXPECT_NEAR(a.Inverse(130.0 * u).t, u, 1e-14);
  }
}

TEST(ArcLength, StraightLineWithUnevenControlPoints) {
  // Still a line, so A(u) = |Q(u) - Q(0)| although the speed varies.
  const Eigen::Vector3d d(0, 100, 0);
  const PiecewiseBezier3 c = Single(kO, 0.05 * d, 0.6 * d, d);
  const ArcLength a(c);
  EXPECT_NEAR(a.TotalLength(), 100.0, 1e-12);
  for (double u = 0; u <= 1.0; u += 0.05) EXPECT_NEAR(a.Length(u), c.Evaluate(u).norm(), 1e-11);
}

TEST(ArcLength, ParabolaMatchesClosedForm) {
  // (t, t^2) for t in [0, 1]: length (2 sqrt 5 + asinh 2) / 4.
  const PiecewiseBezier3 c = Single(kO, {1.0 / 3, 0, 0}, {2.0 / 3, 1.0 / 3, 0}, {1, 1, 0});
  const ArcLength a(c);
  const double exact = (2.0 * std::sqrt(5.0) + std::asinh(2.0)) / 4.0;
  EXPECT_NEAR(a.TotalLength(), exact, exact * 1e-13);
  for (double t : {0.2, 0.5, 0.8}) {
    const double at = (2 * t * std::sqrt(1 + 4 * t * t) + std::asinh(2 * t)) / 4.0;  // closed form
    EXPECT_NEAR(a.Length(t), at, 1e-13);
  }
}

TEST(ArcLength, QuarterCircleApproximationHasItsKnownError) {
  // The classic cubic quarter circle (k = 4/3 (sqrt 2 - 1)) has radial error at most 2.7e-4
  // of the radius, so its length lies within that fraction of pi r / 2.
  const double r = 1000.0, k = 4.0 / 3.0 * (std::sqrt(2.0) - 1.0);
  const PiecewiseBezier3 c = Single({r, 0, 0}, {r, k * r, 0}, {k * r, r, 0}, {0, r, 0});
  const ArcLength a(c);
  EXPECT_NEAR(a.TotalLength(), (M_PI / 2) * r, 2.8e-4 * r);
  EXPECT_NEAR(a.TotalLength(), PolylineLength(c, 4096), a.TotalLength() * kRelative);
  // Symmetric: the midpoint in u is the midpoint in length.
  EXPECT_NEAR(a.Length(0.5), a.TotalLength() / 2, 1e-10);
}

TEST(ArcLength, CuspOnALineHasPiecewiseClosedForm) {
  // x(t) = 3 t (1 - t): out to 0.75 and back; A = 3t - 3t^2 before t = 1/2, 1.5 - 3t + 3t^2 after.
  const PiecewiseBezier3 c = Single(kO, {1, 0, 0}, {1, 0, 0}, kO);
  const ArcLength a(c);
  EXPECT_NEAR(a.TotalLength(), 1.5, 1e-12);
  for (double t = 0; t <= 1.0; t += 1.0 / 64) {
    const double exact = t <= 0.5 ? 3 * t - 3 * t * t : 1.5 - 3 * t + 3 * t * t;
    EXPECT_NEAR(a.Length(t), exact, 1e-12) << t;
    if (t > 0 && t < 1 && t != 0.5) {
      EXPECT_NEAR(a.Inverse(exact).t, t, 1e-9) << t;
      EXPECT_NEAR(a.Length(a.InverseFast(exact)), exact, kFastMm) << t;
    }
  }
  // The turnaround itself: A⁻¹(0.75) is the cusp.
  EXPECT_NEAR(a.Inverse(0.75).t, 0.5, 1e-6);
  EXPECT_GT(a.NewtonPieceCount(), 0u);  // next to the cusp the table defers to Newton
}

TEST(ArcLength, InverseUndoesLengthOnRandomCurves) {
  testing::Rng rng(8);
  for (int trial = 0; trial < 20; ++trial) {
    const PiecewiseBezier3 c = testing::RandomCurve(rng, 1 + trial % 7);
    const ArcLength a(c);
    EXPECT_NEAR(a.TotalLength(), PolylineLength(c, 2048), a.TotalLength() * kRelative);
    ArcLength::Cursor cursor;
    for (int i = 0; i < 200; ++i) {
      const double u = rng.Uniform(0, c.EndKnot());
      const double s = a.Length(u);
      const CurveParameter p = a.Inverse(s);
      // Compare positions (u itself is ill-conditioned where the speed is small).
      EXPECT_LT((c.segment(p.segment).Evaluate(p.t) - c.Evaluate(u)).norm(), 1e-9 * a.TotalLength())
          << u;
      EXPECT_NEAR(a.Length(p), s, 1e-12 * a.TotalLength());
      EXPECT_NEAR(a.Length(a.InverseFast(s, &cursor)), s, kFastMm);
    }
  }
}

TEST(ArcLength, FastInverseMeetsItsToleranceDensely) {
  testing::Rng rng(9);
  const PiecewiseBezier3 c = testing::RandomCurve(rng, 40);
  const ArcLength a(c);
  double worst = 0;
  ArcLength::Cursor cursor;
  const int n = 20000;
  for (int i = 0; i <= n; ++i) {  // sequential, through the cursor
    const double s = a.TotalLength() * i / n;
    worst = std::max(worst, std::abs(a.Length(a.InverseFast(s, &cursor)) - s));
  }
  EXPECT_LT(worst, a.options().fast_inverse_tolerance_mm * 1.5);
  EXPECT_LT(worst, kFastMm);
}

TEST(ArcLength, CursorGivesTheSameAnswerAsSearch) {
  testing::Rng rng(10);
  const ArcLength a(testing::RandomCurve(rng, 12));
  ArcLength::Cursor cursor;
  for (int i = 0; i < 500; ++i) {
    const double s = rng.Uniform(-10, a.TotalLength() + 10);  // also out of range, and backwards
    const CurveParameter with = a.InverseFast(s, &cursor), without = a.InverseFast(s);
    EXPECT_EQ(with.segment, without.segment);
    EXPECT_EQ(with.t, without.t);
  }
}

TEST(ArcLength, ZeroLengthSegmentInTheMiddle) {
  const Eigen::Vector3d p(10, 0, 0), q(10, 20, 0);
  const std::vector<Bezier3> s = {Bezier3{{kO, p / 3, 2 * p / 3, p}}, Bezier3{{p, p, p, p}},
                                  Bezier3{{p, p + (q - p) / 3, p + 2 * (q - p) / 3, q}}};
  const PiecewiseBezier3 c(s);
  const ArcLength a(c);
  EXPECT_NEAR(a.TotalLength(), 30.0, 1e-12);
  EXPECT_NEAR(a.Length(1.0), 10.0, 1e-12);
  EXPECT_NEAR(a.Length(1.5), 10.0, 1e-12);
  EXPECT_NEAR(a.Length(2.0), 10.0, 1e-12);
  // At the flat stretch's length, the last parameter of the stretch (u = 2); the point is the
  // same wherever on the stretch.
  EXPECT_EQ(a.ToCurveParameter(a.Inverse(a.Length(1.5))), 2.0);
  EXPECT_EQ(a.ToCurveParameter(a.InverseFast(a.Length(1.5))), 2.0);
  const CurveParameter at = a.Inverse(10.0);
  EXPECT_LT((c.segment(at.segment).Evaluate(at.t) - p).norm(), 1e-12);
  EXPECT_NEAR(a.ToCurveParameter(a.Inverse(20.0)), 2.5, 1e-12);
  EXPECT_NEAR(a.ToCurveParameter(a.InverseFast(20.0)), 2.5, 1e-9);
}

TEST(ArcLength, StationaryPathIsOnePoint) {
  const Eigen::Vector3d p(1, 2, 3);
  const PiecewiseBezier3 c(std::vector<Bezier3>(5, Bezier3{{p, p, p, p}}));
  const ArcLength a(c);
  EXPECT_EQ(a.TotalLength(), 0.0);
  for (double s : {-1.0, 0.0, 1.0}) {
    const CurveParameter q = a.Inverse(s), f = a.InverseFast(s);
    EXPECT_EQ(c.segment(q.segment).Evaluate(q.t), p);
    EXPECT_EQ(c.segment(f.segment).Evaluate(f.t), p);
  }
  EXPECT_EQ(a.Length(2.5), 0.0);
}

TEST(ArcLength, ClampsOutOfRange) {
  testing::Rng rng(11);
  const PiecewiseBezier3 c = testing::RandomCurve(rng, 3);
  const ArcLength a(c);
  EXPECT_EQ(a.Length(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(a.Length(99.0), a.TotalLength());
  EXPECT_EQ(a.ToCurveParameter(a.Inverse(-5.0)), 0.0);
  EXPECT_EQ(a.ToCurveParameter(a.Inverse(a.TotalLength() + 5.0)), 3.0);
  ArcLengthOptions bad;
  bad.relative_tolerance = 0.0;
  EXPECT_FALSE(bad.Validate().ok());
}

TEST(ArcLength, ReusedTablesMatchFreshOnesAfterALocalChange) {
  testing::Rng rng(31);
  const PiecewiseBezier3 c = testing::RandomCurve(rng, 30);
  const ArcLength before(c);
  // Change segments 10 to 14 (and split one), as a spatial edit does.
  std::vector<Bezier3> segments = c.segments();
  for (int i = 10; i <= 14; ++i) {
    for (Eigen::Vector3d& b : segments[static_cast<size_t>(i)].b)
      b += Eigen::Vector3d(0.0, 0.3 * (i - 9), 0.1);
  }
  segments[14].b[3] = segments[15].b[0];  // keep it joined to the unchanged part
  const auto halves = segments[12].Split(0.4);
  segments[12] = halves.first;
  segments.insert(segments.begin() + 13, halves.second);
  segments[10].b[0] = segments[9].b[3];
  const PiecewiseBezier3 changed(segments);
  const ArcLength fresh(changed), reused(changed, before);
  EXPECT_NEAR(reused.TotalLength(), fresh.TotalLength(), 1e-9 * fresh.TotalLength());
  EXPECT_EQ(reused.PieceCount(), fresh.PieceCount());
  for (int i = 0; i <= 3100; ++i) {
    const double u = changed.EndKnot() * i / 3100.0;
    ASSERT_NEAR(reused.Length(u), fresh.Length(u), 1e-9) << u;
    const double s = fresh.TotalLength() * i / 3100.0;
    const CurveParameter a = reused.InverseFast(s), b = fresh.InverseFast(s);
    ASSERT_EQ(a.segment, b.segment) << s;
    ASSERT_NEAR(a.t, b.t, 1e-9) << s;
  }
}

}  // namespace
}  // namespace mocap
