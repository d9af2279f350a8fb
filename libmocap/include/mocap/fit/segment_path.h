// Fitting the motion path Q to samples, Schneider-style (Graphics Gems, 1990): chord-length
// parameters, least-squares cubic Béziers with fixed end tangents, Newton
// reparameterisation, and a split at the worst sample when the error stays above the
// tolerance. For noisy capture data the joints and tangents come from local quadratic
// least-squares fits (not from the raw noisy samples), corners and cusps (a marker that
// reverses along a line) split the path first so they stay sharp, and adjacent segments are
// merged where one cubic still meets the tolerance.
//
// Between samples Q is held too, not only at them: a cubic is accepted only when, between
// every two consecutive samples, it is at most `max_arc_ratio` times their chord plus the
// tolerance long (checked on the control polygon of that piece of the cubic, an upper
// bound of its length), and its handles are at most `max_handle_ratio` times its chord.
// A cubic that fails is split like one that misses the tolerance; a two-sample segment,
// which cannot be split, gets shorter handles. So Q cannot loop or double back between
// samples to reach a noisy one, whatever the tolerance.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "mocap/curve/piecewise_bezier.h"
#include "mocap/status.h"

namespace mocap {

struct SegmentPathOptions {
  // Every sample lies within this distance (mm) of Q, measured at its assigned parameter
  // (so its true distance to Q is smaller still).
  double tolerance_mm = 1.0;
  // Newton reparameterisation passes before a split, tried while the error is below
  // `reparameterize_below` times the tolerance (Schneider's threshold, 2). Two passes, not
  // Schneider's four: with the global refinement after, more passes cost 40 % more time for
  // 4 % fewer segments (measured on the 600,000-sample walk of bench/fit_bench.cpp).
  int max_reparameterizations = 2;
  double reparameterize_below = 2.0;
  // Half window (samples) of the local quadratic fits that place joints and tangents; 0
  // uses the raw samples and chords.
  int anchor_half_window = 4;
  // A corner (kept sharp) where the directions over `anchor_half_window` samples before and
  // after a sample have a cosine below this (0: turns of more than 90 degrees).
  double corner_cosine = 0.0;
  // Merge adjacent segments where one cubic still meets the tolerance.
  bool merge_segments = true;
  // Parameters from sample times instead of chord lengths.
  bool time_parameters = false;
  // The noise sigma per axis (mm, > 0) when known; empty (the default): not known, and the
  // test below is off. With it, a segment is
  // kept only when its residuals also look like noise: their mean square at most
  // k sigma^2 (1 + 2.5 / sqrt(m)) for m samples, k = 2 axes across the path (3 on a stretch
  // shorter than 20 sigma), so that no systematic error hides below the tolerance.
  std::optional<double> noise_sigma_mm;
  // The guarantee between samples (see above): Q between consecutive samples i, i + 1 at
  // most max_arc_ratio (|x_{i+1} - x_i| + tolerance_mm) long; 0 turns the check off.
  double max_arc_ratio = 1.5;
  // Least-squares handle lengths are capped at this many times the segment's chord (a
  // longer handle on aligned tangents turns the cubic back on itself); 0: no cap.
  double max_handle_ratio = 1.0;

  // Ok, or kInvalidArgument naming the first option out of its range: tolerance_mm and a
  // given noise_sigma_mm finite and > 0, max_reparameterizations, anchor_half_window (at
  // most 1000) and the ratios finite and >= 0, reparameterize_below >= 1, corner_cosine in
  // [-1, 1].
  Status Validate() const;
};

struct PathSegmentation {
  PiecewiseBezier3 path;            // knots 0, 1, ..., segments
  std::vector<int> segment_of;      // per sample: its segment (in time order)
  std::vector<double> t;            // per sample: local parameter of its closest point there
  std::vector<double> distance_mm;  // per sample: true distance to Q (its segment or a neighbour)
  std::vector<int> corners;         // sample indices kept as corners
  double max_error_mm = 0.0;
  // The largest length of Q between consecutive samples over their chord plus the
  // tolerance (at the final parameters t), and the cubics that failed the check between
  // samples and were split or had their handles shortened.
  double max_arc_ratio = 0.0;
  int repaired_segments = 0;
};

// `samples_mm`: #samples by 3, finite; `times_s`: one increasing time per sample (gaps may
// lie between samples; the path simply continues across them). Joints sit at local fits
// of the samples, or at the sample itself where the local fit is further than the
// tolerance away, so every sample ends within the tolerance of Q.
Result<PathSegmentation> SegmentPath(const Eigen::MatrixX3d& samples_mm,
                                     const std::vector<double>& times_s,
                                     const SegmentPathOptions& options);

}  // namespace mocap
