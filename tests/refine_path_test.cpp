// The global refinement on its own (FitTrack calls it; here it is called directly): on a
// noisy walk it lowers the weighted cost, keeps every sample within the tolerance of Q at
// its true distance, keeps Q's joints continuous, reports how Ceres's solve ended, and
// leaves a segmentation that already fits exactly (samples on one cubic) where it was.
#include "mocap/fit/refine_path.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>
#include <vector>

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
  const PathSegmentation segmented = SegmentPath(p, Times(p.rows(), 120.0), so).value();
  const int segments = segmented.path.SegmentCount();
  RefinePathOptions ro;
  ro.tolerance_mm = so.tolerance_mm;
  ro.noise_sigma_mm = 0.5;
  RefinedPath refined = RefinePath(p, segmented, {}, ro).value();
  const RefineReport& r = refined.report;
  const PathSegmentation& seg = refined.segmentation;
  EXPECT_EQ(seg.segment_of, segmented.segment_of);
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
  RefinePathOptions ro;
  ro.tolerance_mm = so.tolerance_mm;  // no noise: plain least squares
  const RefinedPath refined =
      RefinePath(p, SegmentPath(p, Times(n, 60.0), so).value(), {}, ro).value();
  EXPECT_LE(refined.report.cost_after, refined.report.cost_before + 1e-12);
  EXPECT_LE(refined.segmentation.max_error_mm, so.tolerance_mm);
}

// A short noisy walk and its segmentation at 2.5 mm, for the cases below.
struct Segmented {
  Eigen::MatrixX3d p =
      testing::Generate(testing::TrackKind::kWalk, 2.0, 120.0, 0.5, 7).noisy.positions_mm;
  PathSegmentation seg = SegmentPath(p, Times(p.rows(), 120.0), Options()).value();
  static SegmentPathOptions Options() {
    SegmentPathOptions so;
    so.tolerance_mm = 2.5;
    return so;
  }
};

TEST(RefinePath, NoRoundsGiveTheSegmentationBack) {
  const Segmented s;
  const Eigen::MatrixX3d& p = s.p;
  const PathSegmentation& seg = s.seg;
  RefinePathOptions ro;
  ro.tolerance_mm = Segmented::Options().tolerance_mm;
  ro.rounds = 0;
  const RefinedPath same = RefinePath(p, seg, {}, ro).value();
  EXPECT_EQ(same.report.solver_iterations, 0);
  EXPECT_TRUE(same.report.termination.empty());
  EXPECT_EQ(same.segmentation.t, seg.t);
  EXPECT_EQ(same.segmentation.distance_mm, seg.distance_mm);
  ASSERT_EQ(same.segmentation.path.SegmentCount(), seg.path.SegmentCount());
  for (int k = 0; k < seg.path.SegmentCount(); ++k) {
    for (int j = 0; j < 4; ++j)
      EXPECT_EQ(same.segmentation.path.segment(k).b[j], seg.path.segment(k).b[j]);
  }
}

TEST(RefinePath, RefusesWhatDoesNotBelong) {
  const Segmented s;
  const Eigen::MatrixX3d& p = s.p;
  const PathSegmentation& seg = s.seg;
  RefinePathOptions ro;
  ro.tolerance_mm = Segmented::Options().tolerance_mm;
  const Eigen::MatrixX3d fewer = p.topRows(p.rows() - 1);
  EXPECT_EQ(RefinePath(fewer, seg, {}, ro).status().message(),
            "the segmentation does not belong to these samples");
  EXPECT_EQ(RefinePath(p, seg, {1.0, 2.0}, ro).status().message(),
            "one weight per sample is needed");
}

TEST(RefinePathOptions, ValidateNamesTheField) {
  EXPECT_TRUE(RefinePathOptions{}.Validate().ok());
  struct Case {
    std::function<void(RefinePathOptions*)> change;
    const char* field;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Case> cases = {
      {[](RefinePathOptions* o) { o->tolerance_mm = 0.0; }, "tolerance_mm"},
      {[&](RefinePathOptions* o) { o->tolerance_mm = nan; }, "tolerance_mm"},
      {[](RefinePathOptions* o) { o->noise_sigma_mm = 0.0; }, "noise_sigma_mm"},
      {[](RefinePathOptions* o) { o->rounds = -1; }, "rounds"},
      {[](RefinePathOptions* o) { o->rounds = 101; }, "rounds"},
      {[](RefinePathOptions* o) { o->max_solver_iterations = 0; }, "max_solver_iterations"},
      {[](RefinePathOptions* o) { o->huber_sigmas = 0.0; }, "huber_sigmas"},
      {[](RefinePathOptions* o) { o->length_prior = -1.0; }, "length_prior"},
      {[&](RefinePathOptions* o) { o->max_arc_ratio = nan; }, "max_arc_ratio"},
  };
  for (const Case& c : cases) {
    RefinePathOptions o;
    c.change(&o);
    const Status s = o.Validate();
    EXPECT_EQ(s.code(), ErrorCode::kInvalidArgument) << c.field;
    EXPECT_NE(s.message().find(c.field), std::string::npos) << s.message();
    // RefinePath refuses them before it looks at anything else.
    EXPECT_EQ(RefinePath(Eigen::MatrixX3d(), PathSegmentation{}, {}, o).status().message(),
              s.message());
  }
}

}  // namespace
}  // namespace mocap
