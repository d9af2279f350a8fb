// Fitting a captured track to motions: Q by SegmentPath, S from the samples. Noise-aware:
// the jitter is estimated from the data, the tolerance follows from it (unless given),
// spikes are flagged as outliers and left out, and S is smoothed along the path before it
// is made non-decreasing, so the fit removes noise instead of copying it. Gaps up to
// `max_gap_s` are bridged (Q continues smoothly, S is interpolated monotonically);
// longer gaps split the track into pieces, and nothing is invented there.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "mocap/fit/merge_segments.h"
#include "mocap/fit/noise.h"
#include "mocap/fit/refine_path.h"
#include "mocap/fit/segment_path.h"
#include "mocap/motion/motion.h"
#include "mocap/motion/resample.h"
#include "mocap/take/take.h"

namespace mocap {

struct FitOptions {
  // Max distance (mm) from any kept sample to Q, > 0; empty (the default): automatic,
  // AutomaticTolerance(noise). With the automatic tolerance and no refinement, each
  // segment's residuals must also look like the noise (see `segment_noise_test`).
  std::optional<double> tolerance_mm;
  // Gaps up to this long (s) are bridged; longer ones split the track.
  double max_gap_s = 0.5;
  // A sample further than this many noise sigmas (and three tolerances) from the local fit
  // of its neighbours is an outlier: left out of the fit and reported.
  bool remove_outliers = true;
  double outlier_sigmas = 10.0;
  // ... and never less than this far (mm) from it: on smooth input (a filtered export, a
  // cleanup's own output) the noise is tiny, and a relative threshold alone would flag
  // ordinary motion as spikes.
  double outlier_min_mm = 2.0;
  // A spike is short: a run of more than this many consecutive rows that all stand off
  // their neighbours' quadratic is motion that a quadratic cannot follow (the onset of a
  // fast move, a foot strike, a head turn at 60 Hz), and is kept. On the real takes such
  // runs were smooth in speed and up to 10 rows long; removed, they were filled tens of mm
  // behind the captured motion. 0 allows runs of any length.
  int max_spike_rows = 3;
  // The noise estimate never goes below this (mm), nor below the file's quantisation
  // (Track::quantum_mm / sqrt(12)): a spline fit's output has sigma ~0.01 mm, and
  // thresholds and tolerances that follow such a sigma make a second cleanup chase
  // rounding. 0 turns the absolute floor off.
  double noise_floor_mm = 0.02;
  // The noise sigma (mm, > 0) to use instead of estimating it from the track; empty (the
  // default) estimates it. The cleanup sets it when it fits a track whose gaps it has
  // filled, so that the filled samples, which carry no noise, do not lower the estimate.
  std::optional<double> noise_sigma_mm;
  // Half window (s) of the local quadratic smoothing of the samples' distances along the
  // path before S is fitted (0.05 s: 6 frames at 120 Hz, 50 at 1000 Hz); 0 turns it off.
  double graph_smoothing_s = 0.05;
  // S keeps few keys (FitGraph): every sample's smoothed distance within this tolerance
  // (mm, > 0), or, when it is empty (the default), within `graph_tolerance_sigmas` noise
  // sigmas.
  std::optional<double> graph_tolerance_mm;
  double graph_tolerance_sigmas = 1.0;
  // The paper's plain S: cumulative chord length of the samples (scaled to the length of
  // Q). It follows the noise and overestimates distance travelled; for comparison.
  bool forward_differenced_graph = false;
  // The guarantee on the motion: every kept sample's fitted position P(t_k) within the
  // tolerance, not only its distance to Q. Where the smoothing of S moved the object along
  // the path too far from a sample (a sharp stop, a turnaround), S gets a key at the
  // distance nearest its own that brings P back within the tolerance (see SpaceTimeRules in
  // fit_graph.h; TrackFit::pinned_samples counts them). On by default: a key moves S only
  // as far as the tolerance needs, so it carries little of the sample's noise into S. Off,
  // only the distance to Q is held (and TrackFit still reports the misses).
  bool position_guarantee = true;
  // The global Ceres refinement of Q after the segmentation (see refine_path.h).
  bool refine_path = true;
  // A second Q, fitted to the samples leaned towards their local smoothing (a quadratic in
  // time over lean_window_s each side) by up to lean_fraction of the tolerance, and within
  // the rest of the tolerance of those: where meeting the tolerance makes Q follow the
  // noise (a tolerance of a few noise sigmas), it is shorter and nearer the motion under
  // the noise. The shorter Q through the samples' closest points is kept; either way every
  // sample is within the tolerance of Q. Only with a tolerance given (tolerance_mm > 0):
  // the automatic one is wide enough that Q need not follow the noise. 0 turns it off; at
  // most 0.95. lean_window_s in (0, 10].
  double lean_fraction = 0.7;
  double lean_window_s = 0.04;
  RefinePathOptions refine;
  // After the refinement (or the segmentation, without it), neighbouring segments merged
  // wherever one cubic keeps every guarantee of the path (see merge_segments.h): fewer
  // segments at the same tolerance. Only with a tolerance given (tolerance_mm), as for
  // lean_fraction: the automatic one is set from the noise, and there a merge trades
  // closeness to the motion under the noise for a segment (on fit_bench's noisy walk it
  // removed 4 of 4,577 segments; on the generated walks P(t) moved up to 2.4 mm from the
  // truth, against under 2 mm without). Its tolerance_mm, max_arc_ratio and
  // max_handle_ratio are set from the path's.
  bool merge_path = true;
  MergeSegmentsOptions merge;
  // Weigh samples by the file's residuals: a sample whose residual r exceeds the track's
  // median residual r_m weighs (r_m / r)^2, never less than 0.05; others weigh 1.
  bool residual_weights = true;
  // Its tolerance_mm is set from the above; an empty noise_sigma_mm is set to the noise
  // estimate when `segment_noise_test` asks for it.
  SegmentPathOptions path;
  // Without the refinement and with the automatic tolerance, a segment must also leave
  // residuals that look like the noise (SegmentPathOptions::noise_sigma_mm); false turns
  // that test off. With the refinement it is off whatever this says (see FitTrack).
  bool segment_noise_test = true;
  // S between samples: no quarter of a sample interval faster than this many times the
  // largest chord speed of the samples around it (plus the graph tolerance per interval);
  // where it is, the interval's ends become keys of S. 0 turns the check off.
  double graph_speed_ratio = 1.5;
  // A tolerance below this many noise sigmas is one the jitter does not allow: the fit
  // keeps its rules between samples instead of chasing the noise, so some samples may stay
  // further than the tolerance from P; TrackFit::low_tolerance says so.
  double low_tolerance_sigmas = 3.0;

  // Ok, or kInvalidArgument naming the first option out of its range (and the path's and
  // refinement's own, SegmentPathOptions::Validate and RefinePathOptions::Validate).
  Status Validate() const;
};

struct FitPiece {
  FrameRange rows;  // the take's rows this piece covers (gaps inside are bridged)
  Motion motion;
};

struct TrackFit {
  std::vector<FitPiece> pieces;
  NoiseEstimate noise;
  double tolerance_mm = 0.0;
  std::vector<int64_t> outliers;  // rows left out
  // Per row: the true distance from the sample to Q (mm); NaN for gaps and outliers.
  Eigen::VectorXd residual_mm;
  double max_error_mm = 0.0;
  double rms_error_mm = 0.0;
  int segments = 0;                 // of Q, over all pieces
  int graph_keys = 0;               // of S, over all pieces
  double graph_max_error_mm = 0.0;  // largest distance of S from the smoothed samples' s
  int pinned_samples = 0;           // keys of S put at samples' own distances (position_guarantee)
  RefineReport refine;              // summed over all pieces
  // The guarantee on the motion, measured on the final fit: the largest |P(t_k) - x_k| over
  // the kept samples, and how many of them are further than the tolerance (none unless the
  // tolerance is low or position_guarantee is off).
  double max_space_time_error_mm = 0.0;
  int64_t space_time_misses = 0;
  // Between samples: the largest length of Q between consecutive samples over their chord
  // plus the tolerance (the rule keeps it at most SegmentPathOptions::max_arc_ratio), the
  // segments split, shortened or reverted to keep that rule, the keys S got for its speed
  // rule, and S's largest speed over that rule's reference.
  double max_arc_ratio = 0.0;
  int repaired_segments = 0;
  int graph_speed_keys = 0;
  double max_graph_speed_ratio = 0.0;
  // The tolerance is below FitOptions::low_tolerance_sigmas noise sigmas (that many sigmas,
  // in mm): a tolerance the jitter does not allow.
  bool low_tolerance = false;
  double low_tolerance_mm = 0.0;
};

// The first step of FitTrack on its own: the track's noise (with its floors), the
// tolerance that follows from it (or options.tolerance_mm), and the rows that are spikes
// (empty when options.remove_outliers is off).
struct SpikeSearch {
  NoiseEstimate noise;
  double tolerance_mm = 0.0;
  double threshold_mm = 0.0;  // a spike deviates from its neighbours' fit by more
  // How far a cleanup before this one may have moved each sample: 0 on a capture; on a
  // cleanup's output (Track::capture_sigma_mm set) the automatic tolerance of that sigma.
  double moved_mm = 0.0;
  std::vector<int64_t> outliers;  // rows, sorted
};
SpikeSearch FindSpikes(const Track& track, const FitOptions& options = {});

// `rate_hz` and `first_frame` place row i at (first_frame + i) / rate_hz.
Result<TrackFit> FitTrack(const Track& track, double rate_hz, int64_t first_frame,
                          const FitOptions& options = {});

// P(t) of the fit at the frames, NaN where no piece covers them.
Eigen::MatrixX3d ResampleFit(const TrackFit& fit, const FrameTimes& frames);

// The paper's forward-differenced distance: cumulative chord length of the samples.
std::vector<double> ForwardDifferencedDistance(const Eigen::MatrixX3d& samples_mm);

}  // namespace mocap
