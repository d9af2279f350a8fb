// A gap-fill harness with known truth: gaps of chosen lengths are punched into valid
// stretches of a take (the samples kept as the truth), the take is cleaned, and every
// punched gap's fill is scored beside two baselines computed in the same run: a linear fill
// between the gap's neighbours, and a local cubic (per axis, least squares in time through
// the nearest valid frames each side; QTM's "polynomial fill"). Also scored: how far the
// cleanup moved the valid samples next to each gap, against the marker's tolerance.
// Used by bench/fill_bench.cpp (the real capture files) and tests/fill_harness_test.cpp
// (the harness itself, on hand-made takes).
//
// Gap sites are chosen with a seeded splitmix64 (no std:: distributions), so the same take
// and options give the same sites on every platform and standard library.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "mocap/clean/clean.h"
#include "mocap/take/take.h"

namespace mocap::testing {

// splitmix64 (Steele, Lea, Flood 2014), as in Vigna's reference code.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t Next();
  // Uniform in [0, n) for n > 0, by rejection (no modulo bias).
  uint64_t Below(uint64_t n);

 private:
  uint64_t state_;
};

enum class GapKind {
  kInterior,   // inside a valid run, `margin` valid frames kept each side
  kTakeStart,  // the first frames of a valid run that starts at the take's first frame
  kTakeEnd,    // the last frames of a valid run that ends at the take's last frame
};
const char* GapKindName(GapKind kind);

struct GapSite {
  int track = 0;
  FrameRange rows;
  GapKind kind = GapKind::kInterior;
  int64_t length() const { return rows.size(); }
};

struct FillHarnessOptions {
  std::vector<int> lengths = {4, 12, 30, 60};  // gap lengths, frames
  // Interior gaps: the marker must be valid (in the input) for this many frames each side,
  // and the windows gap +- margin of one marker's punched gaps never overlap. It is also
  // the neighbourhood in which moves of the valid samples are measured.
  int margin = 8;
  int gaps_per_length = 1;  // interior gaps per marker and length (fewer where they do not fit)
  // End gaps: per marker, the first frames of its valid run at the take's start and the
  // last frames of its run at the take's end (lengths cycled over `lengths` by marker, so
  // every length is used), when that run is at least length + margin long.
  bool end_gaps = true;
  int cubic_side = 4;  // valid frames each side for the local cubic
  // At most this share of the markers (at least one) has a gap window (gap +- margin) on
  // any frame; 0 for no limit. Real gaps come a few at a time, and a fill that leans on
  // other markers needs them there: punching every marker at once measures a capture no
  // system delivers. The benchmark and the targets test use 0.15.
  double max_concurrent_fraction = 0.0;
  // Per track (by index; missing entries: false): true for no sites on it, e.g. a C3D's
  // computed angles, forces, moments or powers stored as points.
  std::vector<bool> skip_track;
  uint64_t seed = 0x6d6f636170u;  // "mocap"
};

// The .c3d, .trc and .csv files directly in `dir` (extension in any case), sorted; empty
// when `dir` is not a folder.
std::vector<std::string> CaptureTakeFiles(const std::string& dir);

// The sites, sorted by track then first row; at most one kTakeStart and one kTakeEnd per
// track. Deterministic in (take's gaps, options).
std::vector<GapSite> ChooseGapSites(const Take& take, const FillHarnessOptions& options);
// `take` with the sites' rows set to NaN (residual -1 where the track has residuals).
Take PunchGaps(const Take& take, const std::vector<GapSite>& sites);
// CleanOptions' defaults, with max_gap_s raised (if needed) so that the longest of
// `options.lengths` at the take's rate is filled: max(default, (longest + 1) / rate).
CleanOptions FillCleanOptions(const Take& take, const FillHarnessOptions& options);

// The baselines, rows = gap.size() by 3 (NaN where they cannot be made: no valid neighbour
// each side, or for the cubic fewer than `side` valid frames each side within `reach`).
Eigen::MatrixX3d LinearFill(const Track& punched, const FrameRange& gap);
Eigen::MatrixX3d LocalCubicFill(const Track& punched, const FrameRange& gap, int side, int reach);

struct ErrorStats {
  int64_t rows = 0;     // 0: not available (e.g. a baseline at a take end)
  double sum_sq = 0.0;  // of the 3-D error norms, mm^2
  double max_mm = 0.0;
  bool available() const { return rows > 0; }
  double rms_mm() const {
    return rows > 0 ? std::sqrt(sum_sq / static_cast<double>(rows))
                    : std::numeric_limits<double>::quiet_NaN();
  }
  void Add(double error_mm);
  void Merge(const ErrorStats& other);
};
// Error of `fill` (gap.size() by 3) against the truth's rows of `gap`; unavailable if any
// row of the fill is not finite.
ErrorStats FillError(const Eigen::MatrixX3d& fill, const Track& truth, const FrameRange& gap);

struct GapScore {
  GapSite site;
  std::string marker;
  // The cleanup filled the gap: a reported gaps_filled range covers it and every row of the
  // cleaned track there is finite.
  bool filled = false;
  ErrorStats ours, linear, cubic;  // ours only when filled; baselines for interior gaps
  // Largest |cleaned - truth| over the valid truth rows within `margin` of the gap that are
  // not themselves punched, and its row (-1: none). Such a row may have been removed as a
  // spike (then the position guarantee does not hold there).
  double neighbour_move_mm = 0.0;
  int64_t neighbour_move_row = -1;
  bool neighbour_move_is_outlier = false;
  int64_t neighbour_rows_unfilled = 0;  // valid truth rows near the gap the output left NaN
  double tolerance_mm = 0.0;            // the marker's reported tolerance
  bool has_rigid_partner = false;       // see RigidPartners
};

// Scores every site: `truth` is the take before punching, `punched` after, `cleaned` the
// cleanup of `punched`.
std::vector<GapScore> ScoreFills(const Take& truth, const Take& punched,
                                 const std::vector<GapSite>& sites, const CleanResult& cleaned,
                                 const FillHarnessOptions& options);

// Per track: true when another track keeps its distance to this one within `max_std_mm`
// (standard deviation over at least `min_common` frames where both are valid) — a cheap
// sign of a rigid cluster that a fill could lean on.
std::vector<bool> RigidPartners(const Take& take, double max_std_mm = 2.0,
                                int64_t min_common = 100);

struct FillRun {
  Take punched;
  std::vector<GapSite> sites;
  CleanOptions clean_options;
  CleanResult cleaned;
  std::vector<GapScore> scores;
  double clean_seconds = 0.0;  // wall time of CleanTake
};
// Chooses, punches, cleans (FillCleanOptions) and scores. Fails only when CleanTake does.
Result<FillRun> RunFillHarness(const Take& take, const FillHarnessOptions& options = {});

// One row of the table: the scores of one kind and length, pooled.
struct FillSummary {
  GapKind kind = GapKind::kInterior;
  int64_t length = 0;
  int64_t gaps = 0, filled = 0;
  // Pooled over the rows of the filled gaps (the baselines over the same gaps).
  ErrorStats ours, linear, cubic;
  int64_t worse_than_linear = 0;  // filled gaps whose RMS exceeds the linear fill's by > 1 mm
  int64_t worse_than_cubic = 0;   // filled gaps whose RMS exceeds the local cubic's
  double max_neighbour_move_mm = 0.0;
  double max_move_over_tolerance_mm = 0.0;  // max over gaps of (move - tolerance), clamped at 0
  int64_t moves_over_tolerance = 0;         // gaps with a neighbour moved beyond the tolerance
};
// One summary per (kind, length) present, in order of kind then length; only scores for
// which `keep` is true (all when empty).
std::vector<FillSummary> Summarize(const std::vector<GapScore>& scores,
                                   const std::function<bool(const GapScore&)>& keep = {});

// ---- Gaps given in seconds, several markers at once, four baselines (issue 30) ----------

// Per track: a point computed from the markers (a joint centre, a Plug-in Gait bone, a
// virtual marker): a marker point whose distance to some other marker point varies by less
// than `max_spread_mm` (max - min over the frames both are seen, at least 10) over the take.
// Of a group of points so tied, the first in the take's order is kept as the marker and the
// others are flagged.
std::vector<bool> DerivedPoints(const Take& take, double max_spread_mm = 0.001);
// `take` without the tracks flagged in `drop` (its C3D record left out: it follows the
// file's points).
Take WithoutTracks(const Take& take, const std::vector<bool>& drop);

// A plain 3-donor rigid fill of track k's gap: the three markers (valid on the gap and the
// frame each side) whose distance to the marker varies least over the take, not collinear
// (second principal extent >= 15 mm); the marker placed with them from the frame before
// the gap and from the frame after (Umeyama, no scale), the two placements blended linearly
// across the gap. NaN rows when no such three exist.
Eigen::MatrixX3d RigidThreeFill(const Take& punched, size_t k, const FrameRange& gap);
// A plain PCA fill (Gloersen & Federolf 2016): the markers visible through the gap and the
// gapped one, their coordinates per frame centred and normalised, a PCA on (up to 500 of)
// the frames where all are seen, the components that keep 99.9 % of the variance, and the
// gapped marker's coordinates by least squares in their space from the visible ones. The
// markers are taken most-seen first while at least max(50, twice their coordinates) such
// frames remain (at most 30). NaN rows when fewer than three are visible.
Eigen::MatrixX3d PlainPcaFill(const Take& punched, size_t k, const FrameRange& gap);

struct DurationHarnessOptions {
  std::vector<double> durations_s = {0.1, 0.25, 0.5, 1.0, 2.0};
  // Per duration, up to this many windows, each with `markers_per_group` markers gapped at
  // once (the same frames), the windows (gap +- margin) apart; one cleanup per duration.
  int groups_per_duration = 12;
  int markers_per_group = 4;
  int margin = 8;        // valid frames kept each side of a gap (the cubic needs 4)
  int min_markers = 10;  // a take with fewer markers (derived points out) is not scored
  uint64_t seed = 0x6d6f636170u;
};

struct DurationScore {
  size_t duration = 0;  // index into durations_s
  GapSite site;
  std::string marker;
  bool filled = false;  // by the cleanup; when not, `ours` is the linear fill's error
  ErrorStats ours, linear, cubic, rigid, pca;  // the baselines, linear's where unavailable
  FillMethod method = FillMethod::kSpaceTime;  // the cleanup's, when filled
  double expected_error_mm = std::numeric_limits<double>::quiet_NaN();
  int visible_markers = 0;  // other markers valid through the gap and the frame each side
};

struct DurationRun {
  Take truth;  // the take with derived points taken out
  int markers = 0;
  std::vector<int64_t> lengths;  // frames, per duration
  std::vector<DurationScore> scores;
  double clean_seconds = 0.0;
};
// Derived points out, then per duration: windows chosen, punched, cleaned with the default
// options (as a user gets them: space-time fills up to 0.5 s, donors up to 2 s), scored. A take
// with fewer than min_markers markers gives no scores.
Result<DurationRun> RunDurationHarness(const Take& take, const DurationHarnessOptions& options);

// The pooled RMS per method over `scores` of one duration.
struct DurationSummary {
  int64_t gaps = 0, filled = 0;
  ErrorStats ours, linear, cubic, rigid, pca;
  double BestBaselineRms() const;
};
DurationSummary SummarizeDuration(const std::vector<DurationScore>& scores, size_t duration);

}  // namespace mocap::testing
