// The merge pass after the refinement on its own (FitTrack calls it; here it is called
// directly): a cubic cut into pieces merges back into one, a corner stays a joint, and on
// seeded random paths (clean and noisy) the merged path keeps every guarantee: each
// sample's true distance within the tolerance, the rule between samples, tangent
// continuity at the joints that were smooth, and consistent per-sample fields.
#include "mocap/fit/merge_segments.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "generated_tracks.h"
#include "mocap/curve/closest_point.h"
#include "mocap/fit/fit.h"
#include "mocap/fit/refine_path.h"

namespace mocap {
namespace {

using Vec = Eigen::Vector3d;

std::vector<double> Times(Eigen::Index n, double rate_hz) {
  std::vector<double> t(static_cast<size_t>(n));
  for (size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) / rate_hz;
  return t;
}

// De Casteljau: the part of b between parameters u0 < u1.
Bezier3 Piece(const Bezier3& b, double u0, double u1) {
  auto split_right = [](const Bezier3& c, double u) {  // the part after u
    const Vec p01 = c.b[0] + u * (c.b[1] - c.b[0]), p12 = c.b[1] + u * (c.b[2] - c.b[1]);
    const Vec p23 = c.b[2] + u * (c.b[3] - c.b[2]);
    const Vec q0 = p01 + u * (p12 - p01), q1 = p12 + u * (p23 - p12);
    return Bezier3{{q0 + u * (q1 - q0), q1, p23, c.b[3]}};
  };
  auto split_left = [](const Bezier3& c, double u) {  // the part before u
    const Vec p01 = c.b[0] + u * (c.b[1] - c.b[0]), p12 = c.b[1] + u * (c.b[2] - c.b[1]);
    const Vec p23 = c.b[2] + u * (c.b[3] - c.b[2]);
    const Vec q0 = p01 + u * (p12 - p01), q1 = p12 + u * (p23 - p12);
    return Bezier3{{c.b[0], p01, q0, q0 + u * (q1 - q0)}};
  };
  const Bezier3 right = split_right(b, u0);
  return split_left(right, (u1 - u0) / (1.0 - u0));
}

// A segmentation of samples taken at parameters `u` of the pieces of `pieces` (per sample
// its piece and local parameter; a joint's sample belongs to the piece before).
PathSegmentation Exact(const std::vector<Bezier3>& pieces, const std::vector<int>& piece_of,
                       const std::vector<double>& local, Eigen::MatrixX3d* samples) {
  PathSegmentation seg;
  seg.path = PiecewiseBezier3(pieces);
  seg.segment_of = piece_of;
  seg.t = local;
  samples->resize(static_cast<Eigen::Index>(local.size()), 3);
  for (size_t i = 0; i < local.size(); ++i) {
    samples->row(static_cast<Eigen::Index>(i)) =
        pieces[static_cast<size_t>(piece_of[i])].Evaluate(local[i]).transpose();
  }
  seg.distance_mm.assign(local.size(), 0.0);
  return seg;
}

// The true distance from p to the path: a dense scan of every segment, then a ternary
// search around the best (independent of the library's Newton projection).
double TrueDistance(const PiecewiseBezier3& path, const Vec& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Bezier3& b : path.segments()) {
    if (ControlBoxDistance2(b, p) >= best) continue;
    constexpr int kSteps = 256;
    double bu = 0;
    double local = best;
    for (int j = 0; j <= kSteps; ++j) {
      const double u = static_cast<double>(j) / kSteps;
      const double d = (b.Evaluate(u) - p).squaredNorm();
      if (d < local) local = d, bu = u;
    }
    double lo = std::max(0.0, bu - 1.0 / kSteps), hi = std::min(1.0, bu + 1.0 / kSteps);
    for (int it = 0; it < 100; ++it) {
      const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
      if ((b.Evaluate(m1) - p).squaredNorm() < (b.Evaluate(m2) - p).squaredNorm())
        hi = m2;
      else
        lo = m1;
    }
    best = std::min({best, local, (b.Evaluate(0.5 * (lo + hi)) - p).squaredNorm()});
  }
  return std::sqrt(best);
}

// The largest length bound of Q between consecutive samples over their chord plus the
// tolerance (the rule between samples, computed here from the public pieces).
double LargestArcRatio(const PathSegmentation& seg, const Eigen::MatrixX3d& p, double tol) {
  double worst = 0;
  for (size_t i = 0; i + 1 < seg.segment_of.size(); ++i) {
    const int a = seg.segment_of[i], b = seg.segment_of[i + 1];
    const PowerCubic pa(seg.path.segment(a)), pb(seg.path.segment(b));
    double length =
        a == b ? PieceLengthBound(pa, seg.t[i], seg.t[i + 1])
               : PieceLengthBound(pa, seg.t[i], 1.0) + PieceLengthBound(pb, 0.0, seg.t[i + 1]);
    for (int k = a + 1; k < b; ++k) {
      const Bezier3& s = seg.path.segment(k);
      length += (s.b[1] - s.b[0]).norm() + (s.b[2] - s.b[1]).norm() + (s.b[3] - s.b[2]).norm();
    }
    const double chord =
        (p.row(static_cast<Eigen::Index>(i + 1)) - p.row(static_cast<Eigen::Index>(i))).norm();
    worst = std::max(worst, length / (chord + tol));
  }
  return worst;
}

// The cosine between the tangents on the two sides of each joint.
std::vector<double> JointCosines(const PiecewiseBezier3& path) {
  std::vector<double> out;
  for (int k = 0; k + 1 < path.SegmentCount(); ++k) {
    const Vec in = path.segment(k).b[3] - path.segment(k).b[2];
    const Vec next = path.segment(k + 1).b[1] - path.segment(k + 1).b[0];
    out.push_back(in.dot(next) / (in.norm() * next.norm()));
  }
  return out;
}

TEST(MergeSegments, ACubicCutIntoPiecesMergesBackIntoOne) {
  const Bezier3 cubic{{Vec(0, 0, 0), Vec(100, 80, 10), Vec(250, -40, 30), Vec(300, 20, 0)}};
  const std::vector<double> cuts = {0.0, 0.2, 0.45, 0.7, 1.0};
  std::vector<Bezier3> pieces;
  for (size_t c = 0; c + 1 < cuts.size(); ++c) pieces.push_back(Piece(cubic, cuts[c], cuts[c + 1]));
  std::vector<int> piece_of;
  std::vector<double> local;
  constexpr int kSamples = 101;
  for (int i = 0; i < kSamples; ++i) {
    const double u = static_cast<double>(i) / (kSamples - 1);
    size_t c = 0;
    while (c + 2 < cuts.size() && u > cuts[c + 1]) ++c;
    piece_of.push_back(static_cast<int>(c));
    local.push_back((u - cuts[c]) / (cuts[c + 1] - cuts[c]));
  }
  Eigen::MatrixX3d p;
  PathSegmentation seg = Exact(pieces, piece_of, local, &p);
  ASSERT_EQ(seg.path.SegmentCount(), 4);
  MergeSegmentsOptions o;
  o.tolerance_mm = 0.01;
  const MergeReport report = MergeSegments(p, o, &seg).value();
  EXPECT_EQ(report.segments_before, 4);
  EXPECT_EQ(report.segments_after, 1);
  ASSERT_EQ(seg.path.SegmentCount(), 1);
  // The merged cubic is the original one: same ends and tangents, the samples on it.
  for (int j = 0; j < 4; ++j) EXPECT_LT((seg.path.segment(0).b[j] - cubic.b[j]).norm(), 0.05) << j;
  EXPECT_LE(seg.max_error_mm, o.tolerance_mm);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    EXPECT_EQ(seg.segment_of[static_cast<size_t>(i)], 0);
    EXPECT_LE(TrueDistance(seg.path, p.row(i).transpose()), o.tolerance_mm);
  }
}

TEST(MergeSegments, ACornerStaysAJointAndAStraightJointGoes) {
  // Three straight segments: along x, on along x (a smooth joint), then along y (a
  // right-angle corner). With a tolerance one cubic could almost meet around the corner,
  // the first two merge and the corner stays.
  auto line = [](const Vec& a, const Vec& b) {
    return Bezier3{{a, a + (b - a) / 3.0, b - (b - a) / 3.0, b}};
  };
  const std::vector<Bezier3> pieces = {line(Vec(0, 0, 0), Vec(100, 0, 0)),
                                       line(Vec(100, 0, 0), Vec(200, 0, 0)),
                                       line(Vec(200, 0, 0), Vec(200, 100, 0))};
  std::vector<int> piece_of;
  std::vector<double> local;
  for (int k = 0; k < 3; ++k) {
    for (int j = k == 0 ? 0 : 1; j <= 20; ++j) {
      piece_of.push_back(k);
      local.push_back(j / 20.0);
    }
  }
  Eigen::MatrixX3d p;
  PathSegmentation seg = Exact(pieces, piece_of, local, &p);
  seg.corners = {40};  // the sample at (200, 0, 0), where segment 1 ends
  MergeSegmentsOptions o;
  o.tolerance_mm = 40.0;
  const MergeReport report = MergeSegments(p, o, &seg).value();
  EXPECT_EQ(report.segments_after, 2);
  ASSERT_EQ(seg.path.SegmentCount(), 2);
  EXPECT_LT((seg.path.segment(0).b[3] - Vec(200, 0, 0)).norm(), 1e-12);
  EXPECT_NEAR(JointCosines(seg.path)[0], 0.0, 1e-12);  // still the right angle
  EXPECT_LT(seg.max_error_mm, 1e-6);                   // the merged line is exact
  EXPECT_EQ(seg.segment_of[40], 0);
  EXPECT_EQ(seg.segment_of[41], 1);

  // Without the corner listed, the tangents alone keep it: they differ on its two sides.
  PathSegmentation unlisted = Exact(pieces, piece_of, local, &p);
  EXPECT_EQ(MergeSegments(p, o, &unlisted).value().segments_after, 2);
}

TEST(MergeSegments, ATwoSegmentBendThatOneCubicCannotHoldStays) {
  // A half circle as two quarter arcs: one cubic with the ends' tangents (antiparallel)
  // misses the middle by far more than the tolerance, so nothing merges.
  constexpr double kArc = 0.5522847498;  // the quarter circle's handle, times the radius
  const double r = 100;
  const std::vector<Bezier3> pieces = {
      Bezier3{{Vec(r, 0, 0), Vec(r, kArc * r, 0), Vec(kArc * r, r, 0), Vec(0, r, 0)}},
      Bezier3{{Vec(0, r, 0), Vec(-kArc * r, r, 0), Vec(-r, kArc * r, 0), Vec(-r, 0, 0)}}};
  std::vector<int> piece_of;
  std::vector<double> local;
  for (int k = 0; k < 2; ++k) {
    for (int j = k == 0 ? 0 : 1; j <= 30; ++j) {
      piece_of.push_back(k);
      local.push_back(j / 30.0);
    }
  }
  Eigen::MatrixX3d p;
  PathSegmentation seg = Exact(pieces, piece_of, local, &p);
  MergeSegmentsOptions o;
  o.tolerance_mm = 1.0;
  EXPECT_EQ(MergeSegments(p, o, &seg).value().segments_after, 2);
}

// Random smooth 3-D paths: sums of a few sinusoids per axis with random frequencies,
// amplitudes and phases, sampled at 120 Hz, with or without noise.
Eigen::MatrixX3d RandomPath(std::mt19937_64* rng, Eigen::Index n, double sigma) {
  std::uniform_real_distribution<double> freq(0.05, 1.2), amp(20, 400), phase(0, 6.283);
  std::normal_distribution<double> noise(0.0, 1.0);
  double f[3][3], a[3][3], ph[3][3];
  for (int axis = 0; axis < 3; ++axis) {
    for (int j = 0; j < 3; ++j)
      f[axis][j] = freq(*rng), a[axis][j] = amp(*rng), ph[axis][j] = phase(*rng);
  }
  Eigen::MatrixX3d p(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / 120.0;
    for (int axis = 0; axis < 3; ++axis) {
      double v = 0;
      for (int j = 0; j < 3; ++j)
        v += a[axis][j] * std::sin(6.283185307 * f[axis][j] * t + ph[axis][j]);
      p(i, axis) = v + sigma * noise(*rng);
    }
  }
  return p;
}

TEST(MergeSegments, SeededRandomPathsKeepEveryGuarantee) {
  int merged_total = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    std::mt19937_64 rng(seed);
    const double sigma = seed % 2 == 0 ? 0.3 : 0.0;
    const Eigen::MatrixX3d p = RandomPath(&rng, 1200, sigma);
    for (double tol : {0.1, 1.0}) {
      if (sigma > 0 && tol < 1.0) continue;  // below the noise the fit keeps its rules instead
      SegmentPathOptions so;
      so.tolerance_mm = tol;
      const PathSegmentation segmented = SegmentPath(p, Times(p.rows(), 120.0), so).value();
      RefinePathOptions ro;
      ro.tolerance_mm = tol;
      if (sigma > 0) ro.noise_sigma_mm = sigma;
      PathSegmentation seg = RefinePath(p, segmented, {}, ro).value().segmentation;
      const PathSegmentation refined = seg;
      const double ratio_before = LargestArcRatio(refined, p, tol);
      MergeSegmentsOptions mo;
      mo.tolerance_mm = tol;
      const MergeReport report = MergeSegments(p, mo, &seg).value();
      const std::string what = "seed " + std::to_string(seed) + " tol " + std::to_string(tol);
      EXPECT_EQ(report.segments_before, refined.path.SegmentCount()) << what;
      EXPECT_EQ(report.segments_after, seg.path.SegmentCount()) << what;
      EXPECT_LE(report.segments_after, report.segments_before) << what;
      merged_total += report.segments_before - report.segments_after;
      // Every sample within the tolerance, at its true distance (independently measured)
      // and at the distance the segmentation reports.
      double worst = 0;
      for (Eigen::Index i = 0; i < p.rows(); ++i) {
        const size_t k = static_cast<size_t>(i);
        worst = std::max(worst, TrueDistance(seg.path, p.row(i).transpose()));
        EXPECT_LE(seg.distance_mm[k], tol * (1 + 1e-9)) << what << " sample " << i;
        const Vec q = seg.path.segment(seg.segment_of[k]).Evaluate(seg.t[k]);
        // Its own segment's closest point, or a neighbour's nearer one.
        EXPECT_LE(seg.distance_mm[k], (q - p.row(i).transpose()).norm() + 1e-9)
            << what << " sample " << i;
        EXPECT_GE(seg.t[k], 0.0);
        EXPECT_LE(seg.t[k], 1.0);
        if (k > 0) EXPECT_LE(seg.segment_of[k - 1], seg.segment_of[k]) << what;
      }
      EXPECT_LE(worst, tol * (1 + 1e-9)) << what;
      EXPECT_NEAR(seg.max_error_mm,
                  *std::max_element(seg.distance_mm.begin(), seg.distance_mm.end()), 1e-15);
      // No loops: the rule between samples holds (or is no worse than it was).
      const double ratio = LargestArcRatio(seg, p, tol);
      EXPECT_LE(ratio, std::max(so.max_arc_ratio, ratio_before) + 1e-12) << what;
      EXPECT_NEAR(seg.max_arc_ratio, ratio, 1e-9) << what;
      // Joints continuous in position; every joint left is one of the refined path's, and
      // where the tangents were aligned there they still are (G1 kept; at a corner the
      // merged segment's handle is its own).
      EXPECT_LT(seg.path.ContinuityJumps().first, 1e-9) << what;
      const std::vector<double> cosines = JointCosines(seg.path),
                                before = JointCosines(refined.path);
      int k_before = 0;
      for (int k = 0; k + 1 < seg.path.SegmentCount(); ++k) {
        const Vec joint = seg.path.segment(k).b[3];
        while (k_before + 1 < refined.path.SegmentCount() &&
               (refined.path.segment(k_before).b[3] - joint).norm() > 1e-12)
          ++k_before;
        ASSERT_LT(k_before + 1, refined.path.SegmentCount()) << what << " joint " << k;
        if (before[static_cast<size_t>(k_before)] > 1.0 - 1e-9)
          EXPECT_GT(cosines[static_cast<size_t>(k)], 1.0 - 1e-9) << what << " joint " << k;
        ++k_before;
      }
      // Every segment still has samples.
      std::vector<int> count(static_cast<size_t>(seg.path.SegmentCount()), 0);
      for (int k : seg.segment_of) ++count[static_cast<size_t>(k)];
      for (int c : count) EXPECT_GT(c, 0) << what;
    }
  }
  EXPECT_GT(merged_total, 0);  // the pass does merge on these
}

TEST(MergeSegments, TheFitKeepsItsSpaceTimeGuaranteeWithFewerSegments) {
  for (auto kind : {testing::TrackKind::kWalk, testing::TrackKind::kSharpTurns}) {
    const testing::GeneratedTrack g = testing::Generate(kind, 20.0, 120.0, 0.5, 3);
    FitOptions on, off;
    off.merge_path = false;
    for (FitOptions* o : {&on, &off}) o->tolerance_mm = 1.5;
    const TrackFit merged = FitTrack(g.noisy, 120.0, 0, on).value();
    const TrackFit plain = FitTrack(g.noisy, 120.0, 0, off).value();
    EXPECT_LT(merged.segments, plain.segments) << testing::KindName(kind);
    EXPECT_LE(merged.max_error_mm, 1.5);
    EXPECT_LE(merged.max_space_time_error_mm, 1.5);
    EXPECT_EQ(merged.space_time_misses, 0);
    EXPECT_LE(merged.max_arc_ratio, on.path.max_arc_ratio);
  }
}

TEST(MergeSegments, RefusesWhatDoesNotBelong) {
  Eigen::MatrixX3d p = Eigen::MatrixX3d::Random(10, 3);
  PathSegmentation seg;
  seg.path = PiecewiseBezier3(std::vector<Bezier3>(2));
  seg.segment_of.assign(9, 0);
  seg.t.assign(9, 0.0);
  EXPECT_FALSE(MergeSegments(p, {}, &seg).ok());
  seg.segment_of = {0, 0, 1, 1, 0, 1, 1, 1, 1, 1};
  seg.t.assign(10, 0.0);
  EXPECT_FALSE(MergeSegments(p, {}, &seg).ok());  // out of time order
  EXPECT_FALSE(MergeSegments(p, {}, nullptr).ok());
}

TEST(MergeSegmentsOptions, ValidateNamesTheField) {
  MergeSegmentsOptions o;
  EXPECT_TRUE(o.Validate().ok());
  o.tolerance_mm = 0;
  EXPECT_NE(o.Validate().message().find("tolerance_mm"), std::string::npos);
  o = {};
  o.tolerance_share = 1.5;
  EXPECT_NE(o.Validate().message().find("tolerance_share"), std::string::npos);
  o = {};
  o.max_arc_ratio = -1;
  EXPECT_NE(o.Validate().message().find("max_arc_ratio"), std::string::npos);
  o = {};
  o.give_up_ratio = 0.5;
  EXPECT_NE(o.Validate().message().find("give_up_ratio"), std::string::npos);
  o = {};
  o.max_samples = 1;
  EXPECT_NE(o.Validate().message().find("max_samples"), std::string::npos);
  FitOptions f;
  f.merge.reparameterizations = -1;
  EXPECT_NE(f.Validate().message().find("merge: reparameterizations"), std::string::npos);
}

}  // namespace
}  // namespace mocap
