#include "mocap/fit/segment_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "options_check.h"
#include "portable_random.h"

namespace mocap {
namespace {

struct Samples {
  Eigen::MatrixX3d p;
  std::vector<double> t;
};

Samples Make(int n, double sigma, uint64_t seed, Eigen::Vector3d (*f)(double)) {
  std::mt19937_64 rng(seed);
  ::mocap::testing::PortableNormal noise(0.0, sigma);
  Samples s{Eigen::MatrixX3d(n, 3), std::vector<double>(static_cast<size_t>(n))};
  for (int i = 0; i < n; ++i) {
    s.t[static_cast<size_t>(i)] = i / 120.0;
    s.p.row(i) = (f(i / 120.0) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng))).transpose();
  }
  return s;
}

Eigen::Vector3d Walk(double t) {
  return {1300 * t, 400 * std::sin(0.785 * t), 950 + 25 * std::sin(11.3 * t)};
}
Eigen::Vector3d Saw(double t) {
  return Eigen::Vector3d(2, 1, 0.5).normalized() * 250 * std::sin(M_PI * t);
}

TEST(SegmentPath, EverySampleWithinTheToleranceAtItsTrueDistance) {
  for (double sigma : {0.0, 0.5}) {
    const Samples s = Make(1200, sigma, 3, Walk);
    SegmentPathOptions o;
    o.tolerance_mm = sigma > 0 ? 2.5 : 0.5;
    if (sigma > 0) o.noise_sigma_mm = sigma;  // else not known: no noise test
    const PathSegmentation r = SegmentPath(s.p, s.t, o).value();
    EXPECT_LE(r.max_error_mm, o.tolerance_mm);
    for (Eigen::Index i = 0; i < s.p.rows(); ++i) {
      const size_t k = static_cast<size_t>(i);
      const Eigen::Vector3d q = r.path.segment(r.segment_of[k]).Evaluate(r.t[k]);
      EXPECT_GE((q - s.p.row(i).transpose()).norm(), r.distance_mm[k] - 1e-9);
      // The true distance: no point of the path is closer than the one found (up to 1 %).
      double closest = 1e300;
      for (int seg = std::max(0, r.segment_of[k] - 1);
           seg <= std::min(r.path.SegmentCount() - 1, r.segment_of[k] + 1); ++seg) {
        for (int j = 0; j <= 400; ++j)
          closest = std::min(
              closest, (r.path.segment(seg).Evaluate(j / 400.0) - s.p.row(i).transpose()).norm());
      }
      EXPECT_LE(r.distance_mm[k], closest * 1.01 + 1e-3) << i;
    }
    const auto [value_jump, slope_jump] = r.path.ContinuityJumps();
    EXPECT_LT(value_jump, 1e-9);
  }
}

TEST(SegmentPath, AReversingMarkerKeepsItsSharpTurnaround) {
  const Samples s = Make(600, 0.5, 4, Saw);  // turns at t = 0.5, 1.5, 2.5, 3.5, 4.5 s
  SegmentPathOptions o;
  o.tolerance_mm = 2.5;
  o.noise_sigma_mm = 0.5;
  const PathSegmentation r = SegmentPath(s.p, s.t, o).value();
  ASSERT_EQ(r.corners.size(), 5u);
  for (size_t c = 0; c < 5; ++c) EXPECT_NEAR(s.t[static_cast<size_t>(r.corners[c])], 0.5 + c, 0.03);
  // No loop: the whole path stays within the tolerance of the line it saws along.
  const Eigen::Vector3d dir = Eigen::Vector3d(2, 1, 0.5).normalized();
  for (int seg = 0; seg < r.path.SegmentCount(); ++seg) {
    for (int j = 0; j <= 50; ++j) {
      const Eigen::Vector3d q = r.path.segment(seg).Evaluate(j / 50.0);
      EXPECT_LT((q - q.dot(dir) * dir).norm(), o.tolerance_mm) << seg;
      EXPECT_LT(std::abs(q.dot(dir)), 250 + o.tolerance_mm) << seg;  // no overshoot past the turn
    }
  }
}

TEST(SegmentPath, AStationaryMarkerNeedsFewSegments) {
  const Samples s = Make(1200, 0.5, 5, [](double) { return Eigen::Vector3d(10, 20, 30); });
  SegmentPathOptions o;
  o.tolerance_mm = 2.5;
  o.noise_sigma_mm = 0.5;
  const PathSegmentation r = SegmentPath(s.p, s.t, o).value();
  EXPECT_LE(r.path.SegmentCount(), 20);
  EXPECT_LE(r.max_error_mm, o.tolerance_mm);
}

TEST(SegmentPath, RejectsBadInput) {
  EXPECT_FALSE(SegmentPath(Eigen::MatrixX3d::Zero(1, 3), {0.0}, {}).ok());
  EXPECT_FALSE(SegmentPath(Eigen::MatrixX3d::Zero(3, 3), {0.0, 0.0, 1.0}, {}).ok());
  Eigen::MatrixX3d nan = Eigen::MatrixX3d::Zero(3, 3);
  nan(1, 1) = NAN;
  EXPECT_FALSE(SegmentPath(nan, {0.0, 0.5, 1.0}, {}).ok());
}

TEST(SegmentPathOptionsTest, ValidateNamesTheFieldOutOfRange) {
  using O = SegmentPathOptions;
  testing::ExpectEachRejectedByName<O>({
      {[](O* o) { o->tolerance_mm = 0.0; }, "tolerance_mm"},
      {[](O* o) { o->noise_sigma_mm = -0.5; }, "noise_sigma_mm"},
      {[](O* o) { o->max_reparameterizations = -1; }, "max_reparameterizations"},
      {[](O* o) { o->reparameterize_below = 0.5; }, "reparameterize_below"},
      {[](O* o) { o->anchor_half_window = -1; }, "anchor_half_window"},
      {[](O* o) { o->corner_cosine = -1.5; }, "corner_cosine"},
      {[](O* o) { o->max_arc_ratio = -1.0; }, "max_arc_ratio"},
      {[](O* o) { o->max_handle_ratio = std::numeric_limits<double>::infinity(); },
       "max_handle_ratio"},
  });
  SegmentPathOptions o;
  o.tolerance_mm = 0.0;
  const Eigen::MatrixX3d p = Eigen::MatrixX3d::Random(10, 3);
  std::vector<double> t(10);
  for (int i = 0; i < 10; ++i) t[static_cast<size_t>(i)] = i;
  EXPECT_EQ(SegmentPath(p, t, o).status().message(), "tolerance_mm must be positive");
}

}  // namespace
}  // namespace mocap
