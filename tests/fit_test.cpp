// FitTrack on the bundled sample take (known truth) and on every real file: the fit at most
// half as far from the truth as the raw samples (RMS), the tolerance guarantee everywhere.
#include "mocap/fit/fit.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

#include "capture_data.h"
#include "capture_params.h"
#include "generated_tracks.h"
#include "mocap/io/csv.h"
#include "mocap/io/take_file.h"
#include "options_check.h"

namespace mocap {
namespace {

const std::string kData = MOCAP_SOURCE_DIR "/data";

TEST(FitTrack, RemovesNoiseFromTheSampleTakeAndKeepsItsGuarantee) {
  const Take raw = ReadCsv(kData + "/sample_take.csv").value().take;
  const Take truth = ReadCsv(kData + "/sample_take_truth.csv").value().take;
  const FrameTimes frames{0.0, raw.frame_rate_hz, raw.FrameCount()};
  for (size_t k = 0; k < raw.tracks.size(); ++k) {
    const Track& track = raw.tracks[k];
    SCOPED_TRACE(track.name);
    const TrackFit fit = FitTrack(track, raw.frame_rate_hz, raw.first_frame).value();
    EXPECT_NEAR(fit.noise.sigma_mm, 0.5, 0.03);
    EXPECT_LE(fit.max_error_mm, fit.tolerance_mm);
    const Eigen::MatrixX3d p = ResampleFit(fit, frames);
    double fit_sq = 0, raw_sq = 0, worst = 0;
    for (int64_t i = 0; i < raw.FrameCount(); ++i) {
      if (std::isfinite(fit.residual_mm[i])) EXPECT_LE(fit.residual_mm[i], fit.tolerance_mm);
      const bool outlier =
          std::find(fit.outliers.begin(), fit.outliers.end(), i) != fit.outliers.end();
      if (!track.IsValid(i) || outlier || !p.row(i).allFinite()) continue;
      const double e = (p.row(i) - truth.tracks[k].positions_mm.row(i)).norm();
      fit_sq += e * e;
      raw_sq += (track.positions_mm.row(i) - truth.tracks[k].positions_mm.row(i)).squaredNorm();
      if (track.name != "TOOL") worst = std::max(worst, e);  // TOOL: a gap over a turnaround
    }
    EXPECT_LE(std::sqrt(fit_sq / raw_sq), 0.5);
    EXPECT_LT(worst, 4 * 0.5);
  }
}

TEST(FitTrack, FlagsEverySpikeAndBridgesOnlyShortGaps) {
  const Take raw = ReadCsv(kData + "/sample_take.csv").value().take;
  const std::pair<const char*, int64_t> spikes[] = {
      {"LASI", 450}, {"RASI", 800}, {"RHAND", 150}, {"TOOL", 1000}};
  for (const auto& [name, row] : spikes) {
    const TrackFit fit = FitTrack(*raw.FindTrack(name), raw.frame_rate_hz, 0).value();
    EXPECT_NE(std::find(fit.outliers.begin(), fit.outliers.end(), row), fit.outliers.end()) << name;
    EXPECT_LE(fit.outliers.size(), 3u) << name;
  }
  // RHAND: 0.75 s gap (rows 480-569) splits it; LASI's 0.1 s gap is bridged.
  const TrackFit hand = FitTrack(*raw.FindTrack("RHAND"), raw.frame_rate_hz, 0).value();
  ASSERT_EQ(hand.pieces.size(), 2u);
  EXPECT_EQ(hand.pieces[0].rows.last, 479);
  EXPECT_EQ(hand.pieces[1].rows.first, 570);
  const TrackFit lasi = FitTrack(*raw.FindTrack("LASI"), raw.frame_rate_hz, 0).value();
  ASSERT_EQ(lasi.pieces.size(), 1u);
  const Eigen::MatrixX3d p = ResampleFit(lasi, FrameTimes{0.0, 120.0, 1200});
  for (int i = 300; i <= 311; ++i)
    EXPECT_TRUE(p.row(i).allFinite()) << i;  // filled through the gap
  FitOptions no_bridge;
  no_bridge.max_gap_s = 0.05;
  EXPECT_EQ(FitTrack(*raw.FindTrack("LASI"), raw.frame_rate_hz, 0, no_bridge).value().pieces.size(),
            2u);
}

TEST(FitTrack, ForwardDifferencedDistanceOverestimatesOnNoisyData) {
  const Take raw = ReadCsv(kData + "/sample_take.csv").value().take;
  const Take truth = ReadCsv(kData + "/sample_take_truth.csv").value().take;
  // A static marker: the paper's forward differences add up the jitter (about 1.1 mm a
  // frame here) into metres of "travel"; the fitted path stays a few mm long.
  const Track& floor = *raw.FindTrack("FLOOR");
  EXPECT_GT(ForwardDifferencedDistance(floor.positions_mm.topRows(890)).back(), 500.0);
  const TrackFit still = FitTrack(floor, 120.0, 0).value();
  for (const FitPiece& piece : still.pieces) EXPECT_LT(piece.motion.path().Length(), 20.0);
  // A walking marker (RASI's first 600 rows: no gap, no spike): forward differences run
  // long, the fitted path matches the true length to a fraction of that excess.
  const Eigen::MatrixX3d noisy = raw.FindTrack("RASI")->positions_mm.topRows(600);
  const Eigen::MatrixX3d clean = truth.FindTrack("RASI")->positions_mm.topRows(600);
  const double true_length = ForwardDifferencedDistance(clean).back();
  const double excess = ForwardDifferencedDistance(noisy).back() - true_length;
  EXPECT_GT(excess, 0.002 * true_length);
  Track part;
  part.name = "RASI";
  part.positions_mm = noisy;
  const TrackFit fit = FitTrack(part, 120.0, 0).value();
  EXPECT_LT(std::abs(fit.pieces[0].motion.path().Length() - true_length), 0.5 * excess);
  // The option builds S that way: it ends at the path's length but runs ahead of the
  // fitted S where the noise adds length.
  FitOptions forward;
  forward.forward_differenced_graph = true;
  const TrackFit f = FitTrack(part, 120.0, 0, forward).value();
  EXPECT_NEAR(f.pieces[0].motion.graph().Distance(5.0), f.pieces[0].motion.path().Length(), 1e-6);
}

// One test per capture file (tests/capture_params.h), so that CTest runs them side by side.
class FitTrackRealFile : public ::testing::TestWithParam<std::string> {};

TEST_P(FitTrackRealFile, EveryKeptSampleIsWithinTheReportedTolerance) {
  MOCAP_NEED_CAPTURE_FILE(GetParam());
  int64_t valid = 0, measured = 0;  // valid samples, and those with a residual (not outliers)
  const Take take = ReadTake(testing::CapturePath(GetParam())).value().take;
  for (const Track& track : take.tracks) {
    Result<TrackFit> fit = FitTrack(track, take.frame_rate_hz, take.first_frame);
    ASSERT_TRUE(fit.ok()) << track.name << ": " << fit.status().ToString();
    for (int64_t i = 0; i < track.FrameCount(); ++i) {
      if (!track.IsValid(i)) continue;
      ++valid;
      if (!std::isfinite(fit->residual_mm[i])) continue;
      ++measured;
      ASSERT_LE(fit->residual_mm[i], fit->tolerance_mm) << track.name << " " << i;
    }
  }
  // Nearly every valid sample is measured: only outliers and samples no piece covers are not
  // (held for each file, so for all of them together).
  EXPECT_GE(measured, valid - valid / 200) << measured << " of " << valid;
}
INSTANTIATE_TEST_SUITE_P(Capture, FitTrackRealFile, ::testing::ValuesIn(testing::CaptureFiles({})),
                         testing::CaptureFileTestName);

TEST(FitTrackRealFiles, TheFolderHoldsEveryTake) {
  MOCAP_NEED_CAPTURE_DATA();
  EXPECT_GE(testing::CaptureFiles({}).size(), 31u)
      << "the capture folder holds 31 takes (PROVENANCE.md)";
}

// Every field out of its range is refused by name, before any work (FitTrack returns the
// same error); an empty tolerance, noise and graph tolerance mean automatic.
TEST(FitOptionsTest, ValidateNamesTheFieldOutOfRange) {
  using O = FitOptions;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  testing::ExpectEachRejectedByName<O>({
      {[](O* o) { o->tolerance_mm = 0.0; }, "tolerance_mm"},
      {[](O* o) { o->tolerance_mm = -1.0; }, "tolerance_mm"},
      {[&](O* o) { o->tolerance_mm = nan; }, "tolerance_mm"},
      {[](O* o) { o->max_gap_s = -0.1; }, "max_gap_s"},
      {[](O* o) { o->outlier_sigmas = -1.0; }, "outlier_sigmas"},
      {[&](O* o) { o->outlier_min_mm = nan; }, "outlier_min_mm"},
      {[](O* o) { o->max_spike_rows = -1; }, "max_spike_rows"},
      {[](O* o) { o->max_spike_rows = 1001; }, "max_spike_rows"},
      {[](O* o) { o->noise_floor_mm = 1001.0; }, "noise_floor_mm"},
      {[](O* o) { o->noise_sigma_mm = 0.0; }, "noise_sigma_mm"},
      {[](O* o) { o->graph_smoothing_s = -1.0; }, "graph_smoothing_s"},
      {[](O* o) { o->graph_tolerance_mm = 0.0; }, "graph_tolerance_mm"},
      {[](O* o) { o->graph_tolerance_sigmas = 0.0; }, "graph_tolerance_sigmas"},
      {[](O* o) { o->lean_fraction = 0.96; }, "lean_fraction"},
      {[](O* o) { o->lean_window_s = 0.0; }, "lean_window_s"},
      {[](O* o) { o->graph_speed_ratio = -1.0; }, "graph_speed_ratio"},
      {[&](O* o) { o->low_tolerance_sigmas = nan; }, "low_tolerance_sigmas"},
      {[](O* o) { o->path.corner_cosine = 2.0; }, "path: corner_cosine"},
      {[](O* o) { o->refine.rounds = -1; }, "refine: rounds"},
  });
  FitOptions bad;
  bad.tolerance_mm = -1.0;
  const Track track = testing::Generate(testing::TrackKind::kWalk, 1.0, 120.0, 0.5, 1).noisy;
  EXPECT_EQ(FitTrack(track, 120.0, 0, bad).status().message(), bad.Validate().message());
}

// An empty tolerance is the automatic one: the same fit as the tolerance it chooses, given.
TEST(FitOptionsTest, AnEmptyToleranceIsTheAutomaticOne) {
  const Track track = testing::Generate(testing::TrackKind::kWalk, 5.0, 120.0, 0.5, 2).noisy;
  const TrackFit automatic = FitTrack(track, 120.0, 0).value();
  FitOptions given;
  given.tolerance_mm = automatic.tolerance_mm;
  given.lean_fraction = 0.0;  // the leaned second fit runs only with a given tolerance
  given.merge_path = false;   // and so does the merge pass
  const TrackFit same = FitTrack(track, 120.0, 0, given).value();
  EXPECT_EQ(same.tolerance_mm, automatic.tolerance_mm);
  EXPECT_EQ(same.segments, automatic.segments);
  EXPECT_EQ(same.max_error_mm, automatic.max_error_mm);
}

}  // namespace
}  // namespace mocap
