// The fitting issue's targets on seeded generated tracks with known truth (σ = 0.5 mm per
// axis, 120 Hz): fidelity (the fit at most half as far from the truth as the raw samples,
// RMS, and never further than 4σ), compactness (against the noise-free path and against
// curve_fit_nd's figures quoted in the issue), the turnaround and stationary cases, the
// refinement's gain, time-based parameters, file-residual weights and FitGraph.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "generated_tracks.h"
#include "mocap/fit/fit.h"
#include "mocap/fit/fit_graph.h"
#include "portable_random.h"

namespace mocap {
namespace {

using testing::Generate;
using testing::GeneratedTrack;
using testing::TrackKind;

constexpr double kRate = 120.0;
constexpr double kSigma = 0.5;

struct Fidelity {
  double rms_ratio = 0.0;  // RMS |P(t_i) - truth| over RMS |sample - truth|
  double max_mm = 0.0;     // largest |P(t_i) - truth|
};

Fidelity Measure(const GeneratedTrack& g, const TrackFit& fit) {
  const Eigen::MatrixX3d p = ResampleFit(fit, FrameTimes{0.0, g.rate_hz, g.noisy.FrameCount()});
  double fit_sq = 0, raw_sq = 0;
  Fidelity f;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const double e = (p.row(i) - g.truth.positions_mm.row(i)).norm();
    fit_sq += e * e;
    raw_sq += (g.noisy.positions_mm.row(i) - g.truth.positions_mm.row(i)).squaredNorm();
    f.max_mm = std::max(f.max_mm, e);
  }
  f.rms_ratio = std::sqrt(fit_sq / raw_sq);
  return f;
}

class FidelityTest : public ::testing::TestWithParam<std::tuple<TrackKind, uint64_t>> {};

TEST_P(FidelityTest, FitRemovesNoiseInsteadOfCopyingIt) {
  const auto [kind, seed] = GetParam();
  const GeneratedTrack g =
      Generate(kind, kind == TrackKind::kWalk ? 60.0 : 20.0, kRate, kSigma, seed);
  const TrackFit fit = FitTrack(g.noisy, kRate, 0).value();
  EXPECT_NEAR(fit.noise.sigma_mm, kSigma, 0.05);
  EXPECT_TRUE(fit.outliers.empty()) << "Gaussian noise has no 10-sigma spikes";
  EXPECT_LE(fit.max_error_mm, fit.tolerance_mm);
  const Fidelity f = Measure(g, fit);
  EXPECT_LE(f.rms_ratio, 0.5);
  EXPECT_LE(f.max_mm, 4 * kSigma);
  RecordProperty("rms_ratio", std::to_string(f.rms_ratio));
  RecordProperty("max_mm", std::to_string(f.max_mm));
}

INSTANTIATE_TEST_SUITE_P(
    GeneratedTracks, FidelityTest,
    ::testing::Combine(::testing::Values(TrackKind::kWalk, TrackKind::kReciprocating,
                                         TrackKind::kStationaryThenMoving, TrackKind::kSharpTurns),
                       ::testing::Values(1u, 2u, 3u)),
    [](const auto& info) {
      return std::string(testing::KindName(std::get<0>(info.param))) + "_seed" +
             std::to_string(std::get<1>(info.param));
    });

TEST(FitCompactness, NoisyWalkNeedsNoMoreSegmentsThanTheCleanPathAtOneMillimetre) {
  const GeneratedTrack clean = Generate(TrackKind::kWalk, 60.0, kRate, 0.0, 1);
  FitOptions one_mm;
  one_mm.tolerance_mm = 1.0;
  const TrackFit at_1mm = FitTrack(clean.noisy, kRate, 0, one_mm).value();
  EXPECT_LE(at_1mm.max_error_mm, 1.0);
  for (uint64_t seed : {1u, 2u}) {
    const GeneratedTrack noisy = Generate(TrackKind::kWalk, 60.0, kRate, kSigma, seed);
    const TrackFit fit = FitTrack(noisy.noisy, kRate, 0).value();
    EXPECT_LE(fit.segments, at_1mm.segments)
        << seed;  // docs/commands.md: fewer than the clean path
    EXPECT_LE(fit.segments, 805) << "1.5 times curve_fit_nd's 537";
  }
}

// curve_fit_nd (github.com/ideasman42/curve-fit-nd at eff854b, Blender's fitter) on the
// same noise-free samples, measured with a driver outside this repository (see
// docs/benchmarks.md): segments, plain / refit mode, each at a max true distance below the
// tolerance. Walk 60 s at 120 Hz: 390 / 404 at 1 mm, 811 / 852 at 0.1 mm (the issue quotes
// 537 and 1,009). Sharp turns 60 s at 120 Hz: 344 / 99 at 1 mm, 492 / 99 at 0.1 mm.
struct CurveFitNdFigures {
  TrackKind kind;
  double tolerance_mm;
  int plain, refit;
};
constexpr CurveFitNdFigures kCurveFitNd[] = {{TrackKind::kWalk, 1.0, 390, 404},
                                             {TrackKind::kWalk, 0.1, 811, 852},
                                             {TrackKind::kSharpTurns, 1.0, 344, 99},
                                             {TrackKind::kSharpTurns, 0.1, 492, 99}};

TEST(FitCompactness, CleanPathsNeedFewerSegmentsThanCurveFitNd) {
  for (const CurveFitNdFigures& theirs : kCurveFitNd) {
    const GeneratedTrack clean = Generate(theirs.kind, 60.0, kRate, 0.0, 1);
    FitOptions o;
    o.tolerance_mm = theirs.tolerance_mm;
    const TrackFit fit = FitTrack(clean.noisy, kRate, 0, o).value();
    const std::string what =
        std::string(testing::KindName(theirs.kind)) + " at " + std::to_string(theirs.tolerance_mm);
    EXPECT_LE(fit.max_error_mm, theirs.tolerance_mm) << what;
    EXPECT_EQ(fit.space_time_misses, 0) << what;
    EXPECT_LT(fit.segments, std::min(theirs.plain, theirs.refit)) << what;
    // The figures for curve_fit_nd on the walk too.
    if (theirs.kind == TrackKind::kWalk)
      EXPECT_LT(fit.segments, theirs.tolerance_mm == 1.0 ? 537 : 1009) << what;
  }
}

TEST(FitCompactness, MergingAfterTheRefinementRemovesSegments) {
  // docs/commands.md: the walk's 288 and 694 segments (at 1 and 0.1 mm) without the merge
  // pass, 271 and 620 with it; the sharp turns' 150 at either, 50 with it (one per leg).
  const std::pair<TrackKind, std::pair<int, int>> cases[] = {{TrackKind::kWalk, {271, 620}},
                                                             {TrackKind::kSharpTurns, {50, 50}}};
  for (const auto& [kind, merged] : cases) {
    const GeneratedTrack clean = Generate(kind, 60.0, kRate, 0.0, 1);
    for (double tolerance : {1.0, 0.1}) {
      FitOptions on, off;
      on.tolerance_mm = off.tolerance_mm = tolerance;
      off.merge_path = false;
      const TrackFit with = FitTrack(clean.noisy, kRate, 0, on).value();
      const TrackFit without = FitTrack(clean.noisy, kRate, 0, off).value();
      EXPECT_LT(with.segments, without.segments) << testing::KindName(kind) << " " << tolerance;
      EXPECT_LE(with.segments, (tolerance == 1.0 ? merged.first : merged.second) + 5)
          << testing::KindName(kind) << " " << tolerance;
      EXPECT_LE(with.max_error_mm, tolerance);
    }
  }
}

TEST(FitTurnaround, ReversalsStayCuspsWithoutLoops) {
  const GeneratedTrack g = Generate(TrackKind::kReciprocating, 20.0, kRate, kSigma, 4);
  const TrackFit fit = FitTrack(g.noisy, kRate, 0).value();
  ASSERT_EQ(fit.pieces.size(), 1u);
  const Motion& motion = fit.pieces[0].motion;
  // 0.8 Hz strokes of 150 mm amplitude along a slanted line: 32 reversals in 20 s. A loop
  // or an overshoot at a reversal would add length; the true length is the noise-free
  // samples' polyline (exact to a part in 10^4 at this rate).
  const double travelled = ForwardDifferencedDistance(g.truth.positions_mm).back();
  EXPECT_NEAR(motion.path().Length(), travelled, 0.005 * travelled);
  EXPECT_GE(fit.pieces[0].motion.path().curve().SegmentCount(), 33);
  // At every reversal (the object at rest) the fit is at the true turning point.
  for (int r = 0; r < 32; ++r) {
    const double t = (0.25 + 0.5 * r) / 0.8;
    const Eigen::Vector3d truth = testing::TruePosition(TrackKind::kReciprocating, t);
    EXPECT_LT((motion.Position(t) - truth).norm(), 4 * kSigma) << "reversal " << r;
  }
}

TEST(FitStationary, AStillMarkerStaysStillAndThenMoves) {
  const GeneratedTrack g = Generate(TrackKind::kStationaryThenMoving, 10.0, kRate, kSigma, 5);
  const TrackFit fit = FitTrack(g.noisy, kRate, 0).value();
  ASSERT_EQ(fit.pieces.size(), 1u);
  const Motion& motion = fit.pieces[0].motion;
  // In the first 3 s the marker travels nothing; the fit's S may creep by a few mm at most.
  EXPECT_LT(motion.graph().Distance(2.9) - motion.graph().Distance(0.0), 3.0);
  const Eigen::Vector3d rest = testing::TruePosition(TrackKind::kStationaryThenMoving, 0.0);
  for (double t = 0.0; t < 3.0; t += 0.1)
    EXPECT_LT((motion.Position(t) - rest).norm(), 4 * kSigma) << t;
  // Afterwards it covers the arc: 0.8 rad/s on a 500 mm radius, 7 s minus the 0.25 s ease.
  const double arc = motion.graph().Distance(10.0) - motion.graph().Distance(3.0);
  EXPECT_GT(arc, 0.95 * 500 * 0.8 * 6.75);
}

TEST(FitRefinement, GlobalRefinementBringsTheFitCloserToTheTruth) {
  const GeneratedTrack g = Generate(TrackKind::kWalk, 30.0, kRate, kSigma, 6);
  FitOptions without;
  without.refine_path = false;
  FitOptions plain = without;  // the same segmentation the refinement starts from
  plain.segment_noise_test = false;
  const TrackFit a = FitTrack(g.noisy, kRate, 0, without).value();
  const TrackFit b = FitTrack(g.noisy, kRate, 0).value();
  const TrackFit c = FitTrack(g.noisy, kRate, 0, plain).value();
  EXPECT_EQ(b.segments, c.segments);
  EXPECT_LT(b.refine.cost_after, b.refine.cost_before);
  EXPECT_LE(b.max_error_mm, b.tolerance_mm);
  EXPECT_LT(Measure(g, b).rms_ratio, Measure(g, c).rms_ratio - 0.2);
  EXPECT_LT(Measure(g, b).rms_ratio,
            Measure(g, a).rms_ratio);  // and better than the noise-tested segmentation
  EXPECT_LT(b.segments, a.segments);
}

TEST(FitOptionsTest, TimeBasedParametersKeepTheGuarantee) {
  const GeneratedTrack g = Generate(TrackKind::kSharpTurns, 20.0, kRate, kSigma, 7);
  FitOptions o;
  o.path.time_parameters = true;
  const TrackFit fit = FitTrack(g.noisy, kRate, 0, o).value();
  EXPECT_LE(fit.max_error_mm, fit.tolerance_mm);
  for (Eigen::Index i = 0; i < fit.residual_mm.size(); ++i)
    ASSERT_LE(fit.residual_mm[i], fit.tolerance_mm) << i;
  EXPECT_LE(Measure(g, fit).rms_ratio, 0.5);
}

TEST(FitOptionsTest, FileResidualsLowerTheWeightOfDoubtfulSamples) {
  // 30 frames pushed 1.5 mm sideways (within the tolerance, so not outliers), which the
  // capture system marked with large residuals. Weighting by the residuals brings the fit
  // nearer the truth there on every seed, by 2 to 41 % (19 % pooled over these 12).
  double pooled_with = 0, pooled_without = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    GeneratedTrack g = Generate(TrackKind::kWalk, 10.0, kRate, kSigma, seed);
    g.noisy.residuals = Eigen::VectorXd::Constant(g.noisy.FrameCount(), 0.4);
    for (int i = 500; i < 530; ++i) {
      g.noisy.positions_mm(i, 2) += 1.5;
      g.noisy.residuals[i] = 4.0;
    }
    FitOptions ignore;
    ignore.residual_weights = false;
    const Eigen::MatrixX3d weighted =
        ResampleFit(FitTrack(g.noisy, kRate, 0).value(), FrameTimes{0.0, kRate, 1200});
    const Eigen::MatrixX3d unweighted =
        ResampleFit(FitTrack(g.noisy, kRate, 0, ignore).value(), FrameTimes{0.0, kRate, 1200});
    double with = 0, without = 0;
    for (int i = 500; i < 530; ++i) {
      with += std::abs(weighted(i, 2) - g.truth.positions_mm(i, 2));
      without += std::abs(unweighted(i, 2) - g.truth.positions_mm(i, 2));
    }
    EXPECT_LT(with, without) << seed;
    pooled_with += with;
    pooled_without += without;
  }
  EXPECT_LT(pooled_with, 0.9 * pooled_without);
}

TEST(FitGraphTest, StraightDistanceNeedsTwoKeys) {
  std::vector<double> t, s;
  for (int i = 0; i <= 100; ++i) t.push_back(i * 0.01), s.push_back(3.0 * i);
  const GraphFit fit = FitGraph(t, s, {}, GraphFitOptions{1e-6}).value();
  const MotionGraph& g = fit.graph;
  EXPECT_EQ(fit.report.keys, 2);
  for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(g.Distance(t[i]), s[i], 1e-9);
}

TEST(FitGraphTest, SeededStepsStayWithinToleranceAndNeverDecrease) {
  std::mt19937_64 rng(9);
  ::mocap::testing::PortableUniform step(0.0, 4.0);
  std::vector<double> t, s = {0.0};
  for (int i = 0; i < 2000; ++i) {
    t.push_back(i / 120.0);
    if (i > 0) s.push_back(s.back() + (i % 400 < 150 ? 0.0 : step(rng)));  // rests and runs
  }
  for (double tolerance : {0.1, 1.0, 5.0}) {
    const GraphFit fit = FitGraph(t, s, {}, GraphFitOptions{tolerance}).value();
    const MotionGraph& g = fit.graph;
    const GraphFitReport& report = fit.report;
    EXPECT_LE(report.max_error_mm, tolerance);
    EXPECT_LT(report.keys, 2000);
    for (size_t i = 0; i < t.size(); ++i)
      ASSERT_LE(std::abs(g.Distance(t[i]) - s[i]), tolerance) << i;
    for (int k = 0; k < g.curve().SegmentCount(); ++k)
      ASSERT_TRUE(IsNonDecreasing(g.curve().segment(k)));
  }
  EXPECT_EQ(FitGraph(t, s, {}, GraphFitOptions{0.0}).status().message(),
            "the graph tolerance must be positive");
  EXPECT_TRUE(GraphFitOptions{}.Validate().ok());
  EXPECT_FALSE(GraphFitOptions{std::numeric_limits<double>::infinity()}.Validate().ok());
}

}  // namespace
}  // namespace mocap
