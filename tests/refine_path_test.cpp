// The global refinement on its own (FitTrack calls it; here it is called directly): on a
// noisy walk it lowers the weighted cost, keeps every sample within the tolerance of Q at
// its true distance, keeps Q's joints continuous, reports how Ceres's solve ended, and
// leaves a segmentation that already fits exactly (samples on one cubic) where it was.
#include "mocap/fit/refine_path.h"

#include <gtest/gtest.h>

#include <string>

#include "generated_tracks.h"

namespace mocap {
namespace {

std::vector<double> Times(Eigen::Index n, double rate_hz) {
  std::vector<double> t(static_cast<size_t>(n));
  for (size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) / rate_hz;
  return t;
}

TEST(RefinePath, LowersTheCostAndKeepsTheTolerance) {
  const testing::GeneratedTrack g =
      testing::Generate(testing::TrackKind::kWalk, 10.0, 120.0, 0.5, 5);
  const Eigen::MatrixX3d& p = g.noisy.positions_mm;
  SegmentPathOptions so;
  so.tolerance_mm = 2.5;
  so.noise_sigma_mm = 0.5;
  PathSegmentation seg = SegmentPath(p, Times(p.rows(), 120.0), so).value();
  const int segments = seg.path.SegmentCount();
  const RefineReport r = RefinePath(p, {}, 0.5, so.tolerance_mm, {}, &seg).value();
  EXPECT_GT(r.solver_iterations, 0);
  EXPECT_LT(r.cost_after, 0.95 * r.cost_before) << r.cost_before;  // it does refine
  EXPECT_LE(r.reverted_segments, segments);
  EXPECT_FALSE(r.termination.empty());
  EXPECT_NE(r.termination, "FAILURE") << r.solver_message;
  EXPECT_EQ(seg.path.SegmentCount(), segments);  // the refinement moves, never splits
  EXPECT_LE(seg.max_error_mm, so.tolerance_mm);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const size_t k = static_cast<size_t>(i);
    const Eigen::Vector3d q = seg.path.segment(seg.segment_of[k]).Evaluate(seg.t[k]);
    EXPECT_LE((q - p.row(i).transpose()).norm(), so.tolerance_mm + 1e-9) << i;
    EXPECT_LE(seg.distance_mm[k], (q - p.row(i).transpose()).norm() + 1e-9) << i;
  }
  EXPECT_LT(seg.path.ContinuityJumps().first, 1e-9);
}

TEST(RefinePath, AnExactFitStaysExact) {
  // Samples on one cubic, parameterised uniformly: the segmentation fits it exactly, and
  // the refinement has nothing to lower.
  const Bezier3 b{{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(100, 50, 0),
                   Eigen::Vector3d(200, 50, 20), Eigen::Vector3d(300, 0, 40)}};
  const int n = 61;
  Eigen::MatrixX3d p(n, 3);
  for (int i = 0; i < n; ++i) p.row(i) = b.Evaluate(static_cast<double>(i) / (n - 1)).transpose();
  SegmentPathOptions so;
  so.tolerance_mm = 0.01;
  PathSegmentation seg = SegmentPath(p, Times(n, 60.0), so).value();
  const RefineReport r = RefinePath(p, {}, 0.0, so.tolerance_mm, {}, &seg).value();
  EXPECT_LE(r.cost_after, r.cost_before + 1e-12);
  EXPECT_LE(seg.max_error_mm, so.tolerance_mm);
}

}  // namespace
}  // namespace mocap
