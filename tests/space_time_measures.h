// Measures of a fitted motion against its samples in space and time, for the space-time
// tests (tests/space_time_test.cpp) and the diagnostics of issue 13:
//   - the loop ratio: the fit resampled at `factor` times the capture rate, the speed of
//     each output interval (distance between consecutive output frames times the output
//     rate) over the largest central-difference speed of the captured samples within
//     +-`window` frames of it (never below `floor_mm_s`), on intervals whose two captured
//     samples and their neighbours on either side are kept (so the interval bridges no gap
//     or removed spike, and the central differences at its ends exist), beside the bound the
//     space-time guarantee itself puts on that ratio;
//   - the space-time error: |P(t_i) - x_i| at every kept sample;
//   - against a known truth: |P(t_i) - truth_i| and the length of Q over the truth's.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "mocap/fit/fit.h"

namespace mocap::testing {

// Per row: valid in the track and not removed by the fit as an outlier.
inline std::vector<char> KeptRows(const Track& track, const TrackFit& fit) {
  std::vector<char> kept(static_cast<size_t>(track.FrameCount()), 0);
  for (int64_t i = 0; i < track.FrameCount(); ++i)
    kept[static_cast<size_t>(i)] = track.IsValid(i) ? 1 : 0;
  for (int64_t r : fit.outliers) kept[static_cast<size_t>(r)] = 0;
  return kept;
}

struct LoopMeasure {
  double worst_ratio = 0.0;  // largest speed ratio over the intervals considered
  int64_t worst_row = -1;    // the captured row the worst interval starts in
  double worst_speed_mm_s = 0.0;
  double worst_reference_mm_s = 0.0;
  int64_t intervals = 0;  // output intervals considered
  int64_t over = 0;       // of them, above `limit`
  // The guarantee's own bound: P within the tolerance of both samples of an interval must
  // cover at least |x_{i+1} - x_i| - 2 tolerance in it, so some output interval in it is at
  // least that fast. Where that speed over the reference is above `limit`, no motion that
  // keeps the guarantee meets the limit there.
  double worst_bound = 0.0;   // largest such bound (a ratio, like worst_ratio)
  int64_t bound_over = 0;     // output intervals in sample intervals whose bound is above `limit`
  int64_t over_feasible = 0;  // output intervals above `limit` where the bound is not
};

inline LoopMeasure MeasureLoops(const Track& track, const TrackFit& fit, double rate_hz,
                                double start_time_s, double limit = 1.5, int factor = 4,
                                int window = 5, double floor_mm_s = 50.0) {
  LoopMeasure m;
  const int64_t n = track.FrameCount();
  if (n < 2) return m;
  const std::vector<char> kept = KeptRows(track, fit);
  auto ok = [&](int64_t i) { return i >= 0 && i < n && kept[static_cast<size_t>(i)] != 0; };
  // Central-difference speed of the captured samples at each row (0 where undefined).
  std::vector<double> central(static_cast<size_t>(n), 0.0);
  for (int64_t i = 1; i + 1 < n; ++i) {
    if (ok(i - 1) && ok(i + 1)) {
      central[static_cast<size_t>(i)] =
          (track.positions_mm.row(i + 1) - track.positions_mm.row(i - 1)).norm() * rate_hz / 2.0;
    }
  }
  const double out_rate = factor * rate_hz;
  const Eigen::MatrixX3d p =
      ResampleFit(fit, FrameTimes{start_time_s, out_rate, factor * (n - 1) + 1});
  for (int64_t i = 0; i + 1 < n; ++i) {
    // The interval and the samples on either side kept: the central differences at both
    // its ends are measured, and it bridges nothing.
    if (!ok(i - 1) || !ok(i) || !ok(i + 1) || !ok(i + 2)) continue;
    double reference = floor_mm_s;
    for (int64_t k = std::max<int64_t>(0, i - window); k <= std::min(n - 1, i + 1 + window); ++k) {
      reference = std::max(reference, central[static_cast<size_t>(k)]);
    }
    const double bound =
        std::max(0.0, (track.positions_mm.row(i + 1) - track.positions_mm.row(i)).norm() -
                          2.0 * fit.tolerance_mm) *
        rate_hz / reference;
    m.worst_bound = std::max(m.worst_bound, bound);
    for (int64_t j = factor * i; j < factor * (i + 1); ++j) {
      if (!p.row(j).allFinite() || !p.row(j + 1).allFinite()) continue;
      const double speed = (p.row(j + 1) - p.row(j)).norm() * out_rate;
      const double ratio = speed / reference;
      ++m.intervals;
      if (ratio > limit) ++m.over;
      if (bound > limit) ++m.bound_over;
      if (ratio > limit && bound <= limit) ++m.over_feasible;
      if (ratio > m.worst_ratio) {
        m.worst_ratio = ratio;
        m.worst_row = i;
        m.worst_speed_mm_s = speed;
        m.worst_reference_mm_s = reference;
      }
    }
  }
  return m;
}

struct SpaceTimeMeasure {
  double max_mm = 0.0;  // largest |P(t_i) - x_i| over the kept samples
  int64_t worst_row = -1;
  int64_t over = 0;  // kept samples further than the fit's tolerance
  int64_t kept = 0;
};

inline SpaceTimeMeasure MeasureSpaceTime(const Track& track, const TrackFit& fit, double rate_hz,
                                         double start_time_s) {
  SpaceTimeMeasure m;
  const std::vector<char> kept = KeptRows(track, fit);
  const Eigen::MatrixX3d p =
      ResampleFit(fit, FrameTimes{start_time_s, rate_hz, track.FrameCount()});
  for (int64_t i = 0; i < track.FrameCount(); ++i) {
    if (!kept[static_cast<size_t>(i)] || !p.row(i).allFinite()) continue;
    ++m.kept;
    const double d = (p.row(i) - track.positions_mm.row(i)).norm();
    if (d > fit.tolerance_mm) ++m.over;
    if (d > m.max_mm) m.max_mm = d, m.worst_row = i;
  }
  return m;
}

// The fit against a known truth (one row per row of the fitted track).
struct TruthMeasure {
  double max_mm = 0.0;  // largest |P(t_i) - truth_i|
  int64_t worst_row = -1;
  double length_ratio = 0.0;  // length of Q (all pieces) over `true_length_mm`
};

inline TruthMeasure MeasureAgainstTruth(const TrackFit& fit, const Eigen::MatrixX3d& truth,
                                        double rate_hz, double start_time_s,
                                        double true_length_mm) {
  TruthMeasure m;
  const Eigen::MatrixX3d p = ResampleFit(fit, FrameTimes{start_time_s, rate_hz, truth.rows()});
  for (Eigen::Index i = 0; i < truth.rows(); ++i) {
    if (!p.row(i).allFinite()) continue;
    const double d = (p.row(i) - truth.row(i)).norm();
    if (d > m.max_mm) m.max_mm = d, m.worst_row = i;
  }
  double length = 0.0;
  for (const FitPiece& piece : fit.pieces) length += piece.motion.path().Length();
  m.length_ratio = length / true_length_mm;
  return m;
}

}  // namespace mocap::testing
