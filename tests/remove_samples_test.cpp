// The edit list's remove_samples, on what the user gets: the positions at the take's frames
// (as `mocap edit` writes them) before and after. Outside the removed frames a marker stays
// within the refit tolerance and every other marker is untouched bit for bit; inside, the
// refill follows the body (on a rigid body, near the truth; on real takes, against the
// captured samples that were taken out, beside the linear and local cubic fills); at a
// piece's end the piece is shortened, and a long stretch splits the piece. The JSON form
// round-trips and its mistakes are named.
#include "mocap/document/remove_samples.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "capture_data.h"
#include "edit_json.h"
#include "fill_harness.h"
#include "mocap/io/take_file.h"
#include "mocap/motion/resample.h"
#include "portable_random.h"

namespace mocap {
namespace {

constexpr double kRate = 120.0;
constexpr int64_t kFrames = 600;  // 5 s

// Four markers on a body that moves and turns (the truth), with seeded noise of 0.3 mm.
struct RigidTake {
  Take take;
  std::vector<Eigen::MatrixX3d> truth;
};

RigidTake MakeRigidTake() {
  RigidTake r;
  r.take.frame_rate_hz = kRate;
  r.take.frame_number_base = 1;
  const std::vector<Eigen::Vector3d> body = {{0, 0, 0}, {120, 0, 10}, {0, 90, -20}, {60, 40, 110}};
  std::mt19937_64 rng(17);
  testing::PortableNormal noise(0.0, 0.3);
  for (size_t k = 0; k < body.size(); ++k) {
    Track track;
    track.name = "M" + std::to_string(k);
    track.positions_mm.resize(kFrames, 3);
    Eigen::MatrixX3d truth(kFrames, 3);
    for (int64_t i = 0; i < kFrames; ++i) {
      const double t = static_cast<double>(i) / kRate;
      const Eigen::Matrix3d turn =
          Eigen::AngleAxisd(0.6 * std::sin(1.3 * t), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
          Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d::UnitX()).toRotationMatrix();
      const Eigen::Vector3d at(400.0 * t, 150.0 * std::sin(2.0 * t),
                               900.0 + 40.0 * std::cos(3 * t));
      truth.row(i) = (at + turn * body[k]).transpose();
      for (int c = 0; c < 3; ++c) track.positions_mm(i, c) = truth(i, c) + noise(rng);
    }
    r.take.tracks.push_back(std::move(track));
    r.truth.push_back(std::move(truth));
  }
  return r;
}

std::vector<MarkerMotions> Fitted(const Take& take) {
  return tool::FitMarkerMotions(take, FitOptions{}, "rigid take").value();
}

// Every marker at the take's frames, as `mocap edit` resamples them.
std::vector<Eigen::MatrixX3d> AtFrames(const Take& take, const std::vector<MarkerMotions>& m) {
  const FrameTimes frames{take.StartTime(), take.frame_rate_hz, take.FrameCount()};
  std::vector<Eigen::MatrixX3d> out;
  for (const MarkerMotions& marker : m) {
    std::vector<const Motion*> pieces;
    for (const Motion& p : marker.pieces) pieces.push_back(&p);
    out.push_back(ResamplePieces(pieces, frames));
  }
  return out;
}

Edit Removal(std::vector<std::string> markers, int64_t first, int64_t last) {
  Edit e;
  e.op = EditOp::kRemoveSamples;
  e.markers = std::move(markers);
  e.frame_first = first;
  e.frame_last = last;
  return e;
}

// The largest distance between two versions of a marker at the frames outside [lo, hi]
// (rows); -1 when one has a position where the other has none.
double WorstOutside(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b, int64_t lo, int64_t hi) {
  double worst = 0.0;
  for (int64_t i = 0; i < a.rows(); ++i) {
    if (i >= lo && i <= hi) continue;
    if (a.row(i).allFinite() != b.row(i).allFinite()) return -1.0;
    if (a.row(i).allFinite()) worst = std::max(worst, (a.row(i) - b.row(i)).norm());
  }
  return worst;
}

bool SameBits(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  if (a.rows() != b.rows()) return false;
  for (int64_t i = 0; i < a.rows(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const double x = a(i, c), y = b(i, c);
      if (!(x == y || (std::isnan(x) && std::isnan(y)))) return false;
    }
  }
  return true;
}

TEST(RemoveSamples, AStretchInsideIsRefilledByThePartnersAndNothingElseMoves) {
  const RigidTake r = MakeRigidTake();
  std::vector<MarkerMotions> markers = Fitted(r.take);
  const std::vector<Eigen::MatrixX3d> before = AtFrames(r.take, markers);
  // Frames 201..212 in the file's numbering (base 1): rows 200..211.
  std::vector<std::string> warnings;
  std::vector<RemovedSamples> report;
  ASSERT_TRUE(
      RemoveSamples(Removal({"M1"}, 201, 212), r.take, &markers, &warnings, {}, &report).ok());
  EXPECT_TRUE(warnings.empty());
  ASSERT_EQ(report.size(), 1u);
  EXPECT_EQ(report[0].marker, "M1");
  EXPECT_EQ(report[0].removed, 12);
  // Both methods are tried on the marker's own frames beside the stretch; the one that
  // misses them least fills it.
  EXPECT_TRUE(report[0].filled_by == "rigid" || report[0].filled_by == "space_time")
      << report[0].filled_by;
  ASSERT_EQ(markers[1].pieces.size(), 1u);
  const std::vector<Eigen::MatrixX3d> after = AtFrames(r.take, markers);
  for (size_t k : {0u, 2u, 3u}) EXPECT_TRUE(SameBits(before[k], after[k])) << "marker " << k;
  const double outside = WorstOutside(before[1], after[1], 200, 211);
  EXPECT_GE(outside, 0.0);
  EXPECT_LE(outside, RemoveSamplesOptions{}.refit_tolerance_mm + 1e-9);
  // Inside: where the body put the marker (the partners' fits carry their own fit error).
  double worst_truth = 0.0, moved = 0.0;
  for (int64_t i = 200; i <= 211; ++i) {
    worst_truth = std::max(worst_truth, (after[1].row(i) - r.truth[1].row(i)).norm());
    moved = std::max(moved, (after[1].row(i) - before[1].row(i)).norm());
  }
  EXPECT_LT(worst_truth, 1.5);
  std::printf("refilled 12 frames of a rigid body: %.2f mm from the truth at worst\n", worst_truth);
  EXPECT_GT(moved, 0.0);  // the stretch was refitted, not copied
}

TEST(RemoveSamples, EverySelectedMarkerIsRemovedBeforeAnyIsFilled) {
  const RigidTake r = MakeRigidTake();
  std::vector<MarkerMotions> markers = Fitted(r.take);
  const std::vector<Eigen::MatrixX3d> before = AtFrames(r.take, markers);
  std::vector<std::string> warnings;
  std::vector<RemovedSamples> report;
  // Three of four markers out at once: no three partners are left, so the fill is the
  // space-time one, for each of them.
  ASSERT_TRUE(
      RemoveSamples(Removal({"M0", "M1", "M2"}, 301, 306), r.take, &markers, &warnings, {}, &report)
          .ok());
  ASSERT_EQ(report.size(), 3u);
  for (const RemovedSamples& s : report) EXPECT_EQ(s.filled_by, "space_time") << s.marker;
  const std::vector<Eigen::MatrixX3d> after = AtFrames(r.take, markers);
  EXPECT_TRUE(SameBits(before[3], after[3]));
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(WorstOutside(before[k], after[k], 300, 305), 0.05 + 1e-9);
    for (int64_t i = 300; i <= 305; ++i)
      EXPECT_LT((after[k].row(i) - r.truth[k].row(i)).norm(), 3.0) << k << " row " << i;
  }
}

TEST(RemoveSamples, AtAPiecesEndThePieceIsShortenedAndALongStretchSplitsIt) {
  const RigidTake r = MakeRigidTake();
  std::vector<MarkerMotions> markers = Fitted(r.take);
  const std::vector<Eigen::MatrixX3d> before = AtFrames(r.take, markers);
  std::vector<std::string> warnings;
  std::vector<RemovedSamples> report;
  ASSERT_TRUE(RemoveSamples(Removal({"M2"}, 1, 10), r.take, &markers, &warnings, {}, &report).ok());
  EXPECT_EQ(report.at(0).filled_by, "trimmed");
  // A stretch of 1 s, past the fit's max_gap_s of 0.5 s: three rigid partners fill it (the
  // donors' reach, max_donor_gap_s, is 2 s); with that reach cut to 0.5 s it is left as a
  // gap and splits the piece.
  {
    std::vector<MarkerMotions> copy = markers;
    std::vector<RemovedSamples> filled;
    ASSERT_TRUE(
        RemoveSamples(Removal({"M2"}, 301, 420), r.take, &copy, &warnings, {}, &filled).ok());
    EXPECT_EQ(filled.at(0).filled_by, "rigid");
    EXPECT_EQ(copy[2].pieces.size(), 1u);
  }
  RemoveSamplesOptions short_reach;
  short_reach.fill.max_donor_gap_s = 0.5;
  ASSERT_TRUE(
      RemoveSamples(Removal({"M2"}, 301, 420), r.take, &markers, &warnings, short_reach, &report)
          .ok());
  EXPECT_EQ(report.at(1).filled_by, "left as a gap");
  EXPECT_EQ(markers[2].pieces.size(), 2u);
  const std::vector<Eigen::MatrixX3d> after = AtFrames(r.take, markers);
  for (int64_t i = 0; i < kFrames; ++i) {
    const bool gone = i <= 9 || (i >= 300 && i <= 419);
    EXPECT_EQ(after[2].row(i).allFinite(), !gone) << "row " << i;
    if (!gone) EXPECT_LE((after[2].row(i) - before[2].row(i)).norm(), 0.05 + 1e-9) << i;
  }
  // A removal that leaves one frame on its own (frames 421..599 of the piece 421..600): that
  // frame makes no motion, becomes a gap too, and the warning says so.
  warnings.clear();
  ASSERT_TRUE(RemoveSamples(Removal({"M2"}, 421, 599), r.take, &markers, &warnings).ok());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("1 frame left on its own by the removal (from frame 600)"),
            std::string::npos)
      << warnings[0];
  // Removing there again finds nothing, and says so.
  warnings.clear();
  ASSERT_TRUE(RemoveSamples(Removal({"M2"}, 311, 320), r.take, &markers, &warnings).ok());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("nothing removed"), std::string::npos) << warnings[0];
}

TEST(RemoveSamples, MistakesAreNamedAndChangeNothing) {
  const RigidTake r = MakeRigidTake();
  std::vector<MarkerMotions> markers = Fitted(r.take);
  const std::vector<Eigen::MatrixX3d> before = AtFrames(r.take, markers);
  std::vector<std::string> warnings;
  const Status outside = RemoveSamples(Removal({"M0"}, 590, 700), r.take, &markers, &warnings);
  EXPECT_FALSE(outside.ok());
  EXPECT_NE(outside.message().find("'frames' [590, 700] are not within the take's frames [1, 600]"),
            std::string::npos)
      << outside.message();
  const Status unknown = RemoveSamples(Removal({"M0", "LFHD"}, 5, 9), r.take, &markers, &warnings);
  EXPECT_NE(unknown.message().find("no marker named 'LFHD'"), std::string::npos);
  Edit shift;
  shift.op = EditOp::kTemporalTranslate;
  EXPECT_FALSE(RemoveSamples(shift, r.take, &markers, &warnings).ok());
  const Status plain = ApplyEdit(Removal({"M0"}, 5, 9), kRate, &markers, &warnings);
  EXPECT_NE(plain.message().find("ApplyTakeEdit"), std::string::npos) << plain.message();
  const std::vector<Eigen::MatrixX3d> after = AtFrames(r.take, markers);
  for (size_t k = 0; k < before.size(); ++k) EXPECT_TRUE(SameBits(before[k], after[k]));
  // Through ApplyTakeEdit the same edit works and keeps the duration.
  double change = 1.0;
  EXPECT_TRUE(ApplyTakeEdit(Removal({"M0"}, 5, 9), r.take, &markers, &warnings, &change).ok());
  EXPECT_EQ(change, 0.0);
}

TEST(RemoveSamples, TheJsonFormRoundTripsAndItsMistakesAreNamed) {
  const std::vector<Edit> edits =
      tool::ParseEditList(R"({"edits": [{"op": "remove_samples", "markers": ["A", "B"],
                                         "frames": [120, 131]}]})",
                          "list.json")
          .value();
  ASSERT_EQ(edits.size(), 1u);
  EXPECT_EQ(edits[0].op, EditOp::kRemoveSamples);
  EXPECT_EQ(edits[0].markers, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(edits[0].frame_first, 120);
  EXPECT_EQ(edits[0].frame_last, 131);
  const std::vector<Edit> back =
      tool::ParseEditList(tool::EditListText(edits), "saved.json").value();
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].markers, edits[0].markers);
  EXPECT_EQ(back[0].frame_first, 120);
  EXPECT_EQ(back[0].frame_last, 131);
  const auto error = [](const std::string& edit) {
    Result<std::vector<Edit>> r = tool::ParseEditList("{\"edits\": [" + edit + "]}", "l.json");
    return r.ok() ? std::string("ok") : r.status().message();
  };
  EXPECT_NE(error(R"({"op": "remove_samples", "frames": [1, 2]})").find("'markers': missing"),
            std::string::npos);
  EXPECT_NE(error(R"({"op": "remove_samples", "markers": "all"})").find("'frames': missing"),
            std::string::npos);
  EXPECT_NE(error(R"({"op": "remove_samples", "markers": "all", "frames": [5, 2]})")
                .find("first <= last"),
            std::string::npos);
  EXPECT_NE(error(R"({"op": "remove_samples", "markers": "all", "frames": [1.5, 2]})")
                .find("whole frame numbers"),
            std::string::npos);
  EXPECT_NE(
      error(R"({"op": "remove_samples", "markers": "all", "frames": [1, 1e300]})").find("'frames'"),
      std::string::npos);
  EXPECT_NE(error(R"({"op": "remove_samples", "markers": "all", "frames": [1, 2],
                      "range_s": [0, 1]})")
                .find("'range_s': not a field of remove_samples"),
            std::string::npos);
  EXPECT_EQ(error(R"({"op": "remove_samples", "markers": "all", "frames": [7, 7]})"), "ok");
}

// Real takes: stretches of 10 captured frames taken out of markers that were captured
// around them, refilled and refitted; the refill against the captured samples that were
// taken out, beside the linear and local cubic fills of the same stretch from the capture
// and the bridge the fit makes over it.
TEST(RemoveSamples, OnRealTakesTheRefillBeatsTheLinearAndCubicFills) {
  MOCAP_NEED_CAPTURE_DATA();
  testing::ErrorStats ours, linear, cubic, bridge;
  int stretches = 0;
  for (const char* file :
       {"c3dorg_s00_Vicon_pyCGM2_Walking01.c3d", "btk_Gait.c3d", "opensim_walking5.c3d"}) {
    const Take take = ReadTake(testing::CapturePath(file)).value().take;
    const std::vector<MarkerMotions> fitted =
        tool::FitMarkerMotions(take, FitOptions{}, file).value();
    std::vector<size_t> tracks;  // fitted[j] is track tracks[j]
    for (size_t t = 0; t < take.tracks.size(); ++t)
      if (take.tracks[t].IsMarker()) tracks.push_back(t);
    constexpr int64_t kLength = 10, kMargin = 12;
    for (size_t j = 0; j < fitted.size() && j < 24; j += 2) {
      const Track& captured = take.tracks[tracks[j]];
      // Two stretches per marker, at a third and two thirds of the take, where the capture
      // is valid for the stretch and the margin each side.
      for (int64_t at : {take.FrameCount() / 3, 2 * take.FrameCount() / 3}) {
        bool valid = at - kMargin >= 0 && at + kLength + kMargin <= take.FrameCount();
        for (int64_t i = at - kMargin; valid && i < at + kLength + kMargin; ++i)
          valid = captured.IsValid(i);
        if (!valid) continue;
        // The marker fitted without the stretch (the fit bridges it), so that nothing of
        // the samples taken out reaches the refill; the bridge is one more baseline.
        Track punched = captured;
        punched.positions_mm.middleRows(at, kLength).setConstant(std::nan(""));
        std::vector<MarkerMotions> markers = fitted;
        markers[j].pieces.clear();
        TrackFit refit = FitTrack(punched, take.frame_rate_hz, take.first_frame).value();
        for (FitPiece& p : refit.pieces) markers[j].pieces.push_back(std::move(p.motion));
        const Eigen::MatrixX3d bridged = AtFrames(take, markers)[j];
        const int64_t number0 = take.frame_number_base + take.first_frame;
        std::vector<std::string> warnings;
        std::vector<RemovedSamples> report;
        ASSERT_TRUE(
            RemoveSamples(Removal({fitted[j].name}, number0 + at, number0 + at + kLength - 1), take,
                          &markers, &warnings, {}, &report)
                .ok())
            << file << " " << fitted[j].name;
        const Eigen::MatrixX3d after = AtFrames(take, markers)[j];
        const FrameRange gap{at, at + kLength - 1};
        const Eigen::MatrixX3d lin = testing::LinearFill(punched, gap);
        const Eigen::MatrixX3d cub = testing::LocalCubicFill(punched, gap, 4, 12);
        for (int64_t i = 0; i < kLength; ++i) {
          const Eigen::RowVector3d truth = captured.positions_mm.row(at + i);
          ours.Add((after.row(at + i) - truth).norm());
          linear.Add((lin.row(i) - truth).norm());
          bridge.Add((bridged.row(at + i) - truth).norm());
          if (cub.row(i).allFinite()) cubic.Add((cub.row(i) - truth).norm());
        }
        ++stretches;
      }
    }
  }
  ASSERT_GT(stretches, 20);
  std::printf(
      "remove_samples on %d real stretches of 10 frames: RMS %.2f mm (linear %.2f, "
      "local cubic %.2f, the fit's bridge %.2f); worst %.1f mm (linear %.1f, cubic "
      "%.1f, bridge %.1f)\n",
      stretches, ours.rms_mm(), linear.rms_mm(), cubic.rms_mm(), bridge.rms_mm(), ours.max_mm,
      linear.max_mm, cubic.max_mm, bridge.max_mm);
  EXPECT_LT(ours.rms_mm(), linear.rms_mm());
  EXPECT_LT(ours.rms_mm(), cubic.rms_mm());
  EXPECT_LT(ours.rms_mm(), bridge.rms_mm());
}

}  // namespace
}  // namespace mocap
