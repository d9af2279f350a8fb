// Cleaning a take: spikes are found on every marker and removed; gaps (and removed spikes)
// up to max_gap_s are filled the way the body moves (fill.h: carried by rigid partners, a
// PCA model of the marker and its donors, or a space-time Hermite with bounded handles,
// whichever misses the marker's own samples least; donors also fill gaps up to
// FillOptions::max_donor_gap_s); then every marker is fitted on the
// space-time curves (Q, S) through its samples and fills and resampled, so jitter goes.
// Long gaps, and gaps no fill passed its check for, are left as gaps. Points that are not
// markers (a C3D's angles, forces, moments, powers) are carried through untouched. What
// was done is reported per marker, with the warnings a person should look at. A BVH take is
// cleaned where its file stores it: the roots' positions as markers, every joint's rotations
// on the rotations (bvh_rotations.h: Euler wraps, gimbal flips, spikes), and the other
// joints' tracks are then the forward kinematics of the cleaned rotations.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mocap/clean/body_model.h"
#include "mocap/clean/bvh_rotations.h"
#include "mocap/clean/fill.h"
#include "mocap/clean/swaps.h"
#include "mocap/clean/track_jumps.h"
#include "mocap/fit/fit.h"
#include "mocap/take/take.h"

namespace mocap {

// The fit options a cleanup starts from: FitOptions' defaults with position_guarantee on.
inline FitOptions CleanFitOptions() {
  FitOptions o;
  o.position_guarantee = true;
  return o;
}

struct CleanOptions {
  // The fit (see fit.h): tolerance_mm (0: from each marker's noise), max_gap_s (gaps up to
  // this long are filled; default 0.5 s), outlier removal, and the position guarantee (on).
  FitOptions fit = CleanFitOptions();
  // Output frame rate (Hz); empty (the default) keeps the input's frames. Another rate
  // resamples the motions on a new grid over the same time span (C3D analog data, which
  // follows the old frames, is then left out, with a warning). BVH takes keep their frames.
  std::optional<double> rate_hz;
  // A marker missing for more than this share of the take is flagged.
  double mostly_missing_fraction = 0.5;
  // How gaps are filled (fill.h); its max_gap_s is taken from fit.max_gap_s.
  FillOptions fill;
  // A filled gap (of three frames or more, across which the object covers more than three
  // noise sigmas) at whose ends the path's directions differ by more than this (degrees)
  // is flagged: the fill follows a smooth path and may cut the corner.
  double sharp_turn_deg = 60.0;
  // A BVH take's rotations (bvh_rotations.h): wraps, flips and spikes fixed, the other rows
  // as captured unless `smooth`.
  BvhRotationCleanOptions rotations;
  // Before anything else, a body model of the take (body_model.h: which markers move
  // together, and the user's donors), from which label swaps are relabelled back (swaps.h)
  // and track jumps cut (track_jumps.h). Swaps on by default, track jumps off (see there).
  BodyModelOptions body;
  SwapOptions swaps;
  TrackJumpOptions track_jumps;

  // Ok, or kInvalidArgument naming the first option out of its range: a given rate_hz
  // finite and positive, mostly_missing_fraction and sharp_turn_deg finite and >= 0
  // (above 1 and 180 nothing is flagged), the fill's (FillOptions::Validate), the fit's
  // (FitOptions::Validate), the rotations' (BvhRotationCleanOptions::Validate) and the body's,
  // swaps' and track jumps' (their Validate).
  Status Validate() const;
};

// What a person should look at, by kind (the report's names in comments).
enum class CleanWarningKind {
  kLongGapLeft,      // "long_gap_left": a gap longer than max_gap_s stays
  kMostlyMissing,    // "mostly_missing": missing for over mostly_missing_fraction of the take
  kMissing,          // "missing": no valid sample at all
  kFillAtSharpTurn,  // "fill_at_sharp_turn": the smooth fill may cut a corner
  kOutliers,         // "outliers": over 5 % of the marker's samples removed
  kFitFailed,        // "fit_failed": the marker is left as it was
  kKeptAsCaptured,   // "kept_as_captured": frames the fit misses, written as captured
  kAnalogDropped,    // "analog_dropped": analog data that follows the old frames left out
  kFillRefused,      // "fill_refused": no fill passed its check; the gap stays
  kRotationSpikes,   // "rotation_spikes": over 5 % of a BVH joint's rows replaced as spikes
  kRotationsLeft,    // "rotations_left": a BVH's rotations could not be cleaned, left as read
  // "low_confidence_fill": a fill kept whose expected error exceeds FillOptions::
  // low_confidence_mm
  kLowConfidenceFill,
  kSwap,       // "swap": markers' samples exchanged (swaps.h), relabelled back
  kTrackJump,  // "track_jump": a marker off its segment for a stretch, cut and filled
};
// The report's name of a kind ("long_gap_left", ...).
const char* CleanWarningKindName(CleanWarningKind kind);

struct CleanWarning {
  std::string marker;  // empty for the take as a whole
  CleanWarningKind kind = CleanWarningKind::kFitFailed;
  std::string message;
  FrameRange rows;  // the rows concerned (empty range for none)
};

// One filled gap: how, with which donors, and how well that method did on stretches of the
// marker's own samples (GapFill::expected_error_mm; NaN when none could be tried).
struct FillRecord {
  FrameRange rows;
  FillMethod method = FillMethod::kSpaceTime;
  std::vector<std::string> partners;  // rigid and pca fills: the donors
  std::string note;                   // why an earlier method was not used, if one was tried
  double expected_error_mm = std::numeric_limits<double>::quiet_NaN();
};

struct MarkerCleanReport {
  std::string name;
  PointKind kind =
      PointKind::kMarker;  // a non-marker point is carried through: nothing else is set
  // True for a BVH joint other than a root: the file stores it as rotations, so its output
  // track is the forward kinematics of the cleaned rotations (CleanReport::rotations) and
  // nothing is looked for on the track itself; only valid_frames, gaps_found (none: a BVH
  // has no gaps) and the changes (rms/max_change_mm: what the rotations' cleanup moved the
  // joint by) are set.
  bool from_rotations = false;
  int64_t valid_frames = 0;  // in the input
  double noise_sigma_mm = 0.0;
  double tolerance_mm = 0.0;
  std::vector<FrameRange> gaps_found;   // the input's gaps (its own flags: residual, NaN)
  std::vector<FrameRange> gaps_filled;  // gaps and removed outliers, now filled
  std::vector<FrameRange> gaps_left;    // longer than max_gap_s (or at the ends): still gaps
  std::vector<int64_t> outliers;        // rows removed as spikes
  // Rows that stood off like spikes but where the marker's rigid partners, as captured,
  // stand off the same way (the whole segment moved in that frame): kept as captured.
  std::vector<int64_t> segment_moves;
  std::vector<FillRecord> fills;       // one per range of gaps_filled, in order
  std::vector<GapFill> refused_fills;  // gaps (also in gaps_left) no fill passed its check for
  int segments = 0;                    // of Q
  int graph_keys = 0;                  // of S
  // Valid, non-outlier rows the fit missed by more than the tolerance, written as captured
  // instead (at the input's rate; at another rate they are only counted in max_change_mm).
  int64_t frames_kept_as_captured = 0;
  // Output against input at the input's valid, non-outlier rows (mm); for a joint
  // `from_rotations`, at every row (spikes of its chain included).
  double rms_change_mm = 0.0;
  double max_change_mm = 0.0;
  bool fitted = false;  // false when the marker had nothing to fit
};

struct CleanReport {
  double input_rate_hz = 0.0, output_rate_hz = 0.0;
  int64_t input_frames = 0, output_frames = 0;
  std::vector<MarkerCleanReport> markers;
  std::vector<CleanWarning> warnings;
  // Totals over the markers (BVH joints from_rotations and non-marker points not counted).
  int64_t gaps_found = 0, gaps_filled = 0, gaps_left = 0, frames_filled = 0, outliers = 0;
  int64_t rigid_fills = 0, space_time_fills = 0, pca_fills = 0, fills_refused = 0;
  int64_t low_confidence_fills = 0;  // expected error above FillOptions::low_confidence_mm
  int64_t segment_moves = 0;
  int64_t non_marker_points = 0;
  double max_change_mm = 0.0;
  // A BVH take's rotations, per joint with rotation channels (empty for other formats), and
  // their totals: what reaches the output file.
  std::vector<JointRotationReport> rotations;
  int64_t rotation_spikes = 0, euler_wraps = 0, gimbal_flips = 0, rotation_rows_changed = 0;
  double max_rotation_change_deg = 0.0;  // at rows that are not spikes
  // The body model the swaps and jumps were judged by (built from the input; empty with
  // both off), what was repaired (rows as the input's), and the totals: swapped stretches
  // and their marker-rows relabelled, jumps and their rows cut.
  BodyModel body;
  std::vector<SwapRepair> swaps;
  std::vector<TrackJump> track_jumps;
  int64_t swap_count = 0, swapped_rows = 0, track_jump_count = 0, jump_rows_cut = 0;
};

struct CleanResult {
  Take take;  // the cleaned take: the input's other parts (C3D parameters, BVH rotations) kept
  CleanReport report;
  std::vector<TrackFit> fits;  // one per track (no pieces where it was not fitted), for plots
};

// Cleans every track of `take`. Fails only on invalid options or a take that does not
// validate; a marker that cannot be fitted is left as it was and reported.
Result<CleanResult> CleanTake(const Take& take, const CleanOptions& options = {});

}  // namespace mocap
