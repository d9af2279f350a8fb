#include "mocap/fit/fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include <Eigen/Dense>

#include "mocap/fit/fit_graph.h"
#include "mocap/fit/isotonic.h"
#include "fit/local_quadratic.h"

namespace mocap {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A spike deviates from its neighbours' local fit more than this many times the median
// deviation of the samples within kOutlierContextRows rows (or five half windows) of it.
constexpr double kOutlierContextFactor = 6.0;
constexpr int64_t kOutlierContextRows = 15;

// Value at x0 of the quadratic least-squares fit to (x, y) pairs.
template <typename Y>
Y QuadraticAt(const std::vector<double>& x, const std::vector<Y>& y, double x0) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, Eigen::Dynamic> rhs = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, Y::RowsAtCompileTime);
  for (size_t i = 0; i < x.size(); ++i) {
    const double d = x[i] - x0;
    const Eigen::Vector3d b(1, d, d * d);
    m += b * b.transpose();
    rhs += b * y[i].transpose();
  }
  if (x.size() < 3) {
    Y mean = Y::Zero();
    for (const Y& v : y) mean += v;
    return mean / static_cast<double>(y.size());
  }
  return (m.ldlt().solve(rhs)).row(0).transpose();
}

// Rows whose sample sits far from the quadratic through its valid neighbours.
std::vector<int64_t> FindOutliers(const Track& track, double threshold_mm, int half_window) {
  const int64_t n = track.FrameCount();
  std::vector<double> x;
  std::vector<Eigen::Vector3d> y;
  // Distance of row i from the quadratic through its valid neighbours, leaving out the rows
  // in `excluded` (sorted); nothing when fewer than four neighbours remain.
  const std::vector<double> weights = internal::QuadraticCenterWeights(half_window, true);
  auto deviation = [&](int64_t i, const std::vector<int64_t>& excluded) -> std::optional<double> {
    if (excluded.empty() && i >= half_window && i + half_window < n) {
      // A full window: the fit is a fixed weighted sum, if every neighbour is valid.
      Eigen::Vector3d fitted = Eigen::Vector3d::Zero();
      bool full = true;
      for (int64_t k = -half_window; k <= half_window && full; ++k) {
        if (k == 0) continue;
        const auto row = track.positions_mm.row(i + k);
        full = row.allFinite();
        fitted += weights[static_cast<size_t>(k + half_window)] * row.transpose();
      }
      if (full) return (fitted - track.positions_mm.row(i).transpose()).norm();
    }
    x.clear();
    y.clear();
    int before = 0, after = 0;
    for (int64_t k = std::max<int64_t>(0, i - half_window); k <= std::min(n - 1, i + half_window); ++k) {
      if (k == i || !track.IsValid(k) || std::binary_search(excluded.begin(), excluded.end(), k)) continue;
      x.push_back(static_cast<double>(k));
      y.push_back(track.positions_mm.row(k).transpose());
      (k < i ? before : after) += 1;
    }
    // Only between neighbours: next to a gap or a take's end the quadratic would be
    // extrapolated, and in fast motion that misses a good sample by far more than a spike
    // (a foot next to a gap was taken for a spike and moved by a metre).
    if (x.size() < 4 || before < 2 || after < 2) return std::nullopt;
    return (QuadraticAt(x, y, static_cast<double>(i)) - track.positions_mm.row(i).transpose()).norm();
  };
  // The threshold also follows the motion: a sample is a candidate only when it deviates
  // from its neighbours' fit many times more than the samples around it do from theirs.
  // Fast stretches (a foot strike, a swing) miss a local quadratic by more than a fixed
  // threshold at every sample, and a fixed threshold flags them all; a spike stands out
  // from its own surroundings.
  std::vector<double> dev(static_cast<size_t>(n), kNaN);
  for (int64_t i = 0; i < n; ++i) {
    if (!track.IsValid(i)) continue;
    const std::optional<double> d = deviation(i, {});
    if (d) dev[static_cast<size_t>(i)] = *d;
  }
  const int64_t around = std::max<int64_t>(kOutlierContextRows, 5 * half_window);
  std::vector<double> window;
  std::vector<int64_t> candidates;
  for (int64_t i = 0; i < n; ++i) {
    const double d = dev[static_cast<size_t>(i)];
    if (!(d > threshold_mm)) continue;
    window.clear();
    for (int64_t k = std::max<int64_t>(0, i - around); k <= std::min(n - 1, i + around); ++k) {
      const double v = dev[static_cast<size_t>(k)];
      if (k != i && std::isfinite(v)) window.push_back(v);
    }
    if (!window.empty()) {
      auto mid = window.begin() + static_cast<long>(window.size() / 2);
      std::nth_element(window.begin(), mid, window.end());
      if (!(d > kOutlierContextFactor * *mid)) continue;
    }
    candidates.push_back(i);
  }
  // A spike also pulls its neighbours' fits: test each candidate again without the others.
  std::vector<int64_t> confirmed;
  for (int64_t i : candidates) {
    const std::optional<double> d = deviation(i, candidates);
    if (!d || *d > threshold_mm) confirmed.push_back(i);
  }
  return confirmed;
}

// Per row: the weight from the file's residual (see FitOptions::residual_weights); empty
// when the track has no usable residuals.
std::vector<double> ResidualWeights(const Track& track) {
  if (track.residuals.size() != track.FrameCount()) return {};
  std::vector<double> positive;
  for (Eigen::Index i = 0; i < track.residuals.size(); ++i) {
    if (track.IsValid(i) && track.residuals[i] > 0) positive.push_back(track.residuals[i]);
  }
  if (positive.empty()) return {};
  std::nth_element(positive.begin(), positive.begin() + static_cast<long>(positive.size() / 2), positive.end());
  const double median = positive[positive.size() / 2];
  std::vector<double> w(static_cast<size_t>(track.FrameCount()), 1.0);
  for (Eigen::Index i = 0; i < track.residuals.size(); ++i) {
    const double r = track.residuals[i];
    if (r > median) w[static_cast<size_t>(i)] = std::max(0.05, (median / r) * (median / r));
  }
  return w;
}

}  // namespace

std::vector<double> ForwardDifferencedDistance(const Eigen::MatrixX3d& p) {
  std::vector<double> s(static_cast<size_t>(p.rows()), 0.0);
  for (Eigen::Index i = 1; i < p.rows(); ++i) s[static_cast<size_t>(i)] = s[static_cast<size_t>(i - 1)] + (p.row(i) - p.row(i - 1)).norm();
  return s;
}

SpikeSearch FindSpikes(const Track& track, const FitOptions& options) {
  SpikeSearch r;
  if (options.noise_sigma_mm > 0) {
    r.noise.sigma_mm = options.noise_sigma_mm;
    r.noise.axis_sigma_mm.setConstant(options.noise_sigma_mm);
  } else {
    r.noise = EstimateNoise(track.positions_mm);
  }
  // The floors: rounding to a step q is uniform noise of q / sqrt(12) per axis.
  const double floor = std::max(options.noise_floor_mm, track.quantum_mm / std::sqrt(12.0));
  if (r.noise.sigma_mm < floor) {
    r.noise.sigma_mm = floor;
    r.noise.axis_sigma_mm = r.noise.axis_sigma_mm.cwiseMax(floor);
  }
  const long valid = static_cast<long>(track.ValidCount());
  r.tolerance_mm = options.tolerance_mm > 0 ? options.tolerance_mm : AutomaticTolerance(r.noise.sigma_mm, valid);
  r.threshold_mm = std::max({options.outlier_sigmas * r.noise.sigma_mm, 3.0 * r.tolerance_mm, options.outlier_min_mm});
  if (options.remove_outliers) r.outliers = FindOutliers(track, r.threshold_mm, std::max(3, options.path.anchor_half_window));
  return r;
}

Result<TrackFit> FitTrack(const Track& track, double rate_hz, int64_t first_frame, const FitOptions& options) {
  if (!(rate_hz > 0)) return Status(ErrorCode::kInvalidArgument, "frame rate must be positive");
  TrackFit fit;
  const int64_t n = track.FrameCount();
  fit.residual_mm = Eigen::VectorXd::Constant(n, kNaN);
  SpikeSearch spikes = FindSpikes(track, options);
  fit.noise = spikes.noise;
  fit.tolerance_mm = spikes.tolerance_mm;
  fit.outliers = std::move(spikes.outliers);

  // Samples kept: valid and not outliers.
  std::vector<char> keep(static_cast<size_t>(n), 0);
  for (int64_t i = 0; i < n; ++i) keep[static_cast<size_t>(i)] = track.IsValid(i) ? 1 : 0;
  for (int64_t r : fit.outliers) keep[static_cast<size_t>(r)] = 0;
  // Pieces: runs of kept rows whose gaps are at most max_gap_s.
  // Capped at the track's length first: a huge max_gap_s (1e300) must not overflow the cast.
  const int64_t max_gap_frames = static_cast<int64_t>(
      std::floor(std::min(options.max_gap_s * rate_hz, static_cast<double>(track.FrameCount())) + 1e-9));
  std::vector<std::vector<int64_t>> pieces;
  int64_t last_kept = -1;
  for (int64_t i = 0; i < n; ++i) {
    if (!keep[static_cast<size_t>(i)]) continue;
    if (last_kept < 0 || i - last_kept - 1 > max_gap_frames) pieces.emplace_back();
    pieces.back().push_back(i);
    last_kept = i;
  }

  SegmentPathOptions path_options = options.path;
  path_options.tolerance_mm = fit.tolerance_mm;
  // Without the refinement, segments must also leave residuals that look like the noise
  // (see SegmentPathOptions::noise_sigma_mm) when the tolerance is automatic. The global
  // refinement removes the bias that test guards against, with fewer segments and closer
  // to the truth (measured in tests/fit_test.cpp), so with it the test stays off.
  if (path_options.noise_sigma_mm == 0.0 && options.tolerance_mm <= 0 && !options.refine_path) {
    path_options.noise_sigma_mm = fit.noise.sigma_mm;
  }
  // The refinement keeps the segmentation's rule between samples.
  RefinePathOptions refine_options = options.refine;
  refine_options.max_arc_ratio = path_options.max_arc_ratio;
  // A tolerance the jitter does not allow: Q and S still keep their rules between samples
  // (no loops, no jumps), so the samples P cannot reach without them are counted instead.
  fit.low_tolerance_mm = options.low_tolerance_sigmas * fit.noise.sigma_mm;
  fit.low_tolerance = fit.tolerance_mm < fit.low_tolerance_mm;
  SpaceTimeRules rules;
  rules.position_guarantee = options.position_guarantee && !options.forward_differenced_graph;
  rules.tolerance_mm = fit.tolerance_mm;
  rules.speed_ratio = options.forward_differenced_graph ? 0.0 : options.graph_speed_ratio;
  const std::vector<double> weights = options.residual_weights ? ResidualWeights(track) : std::vector<double>{};
  double sum_sq = 0;
  long counted = 0;
  for (const std::vector<int64_t>& rows : pieces) {
    if (rows.size() < 2) continue;  // a lone sample makes no motion
    const size_t m = rows.size();
    Eigen::MatrixX3d samples(static_cast<Eigen::Index>(m), 3);
    std::vector<double> times(m);
    for (size_t k = 0; k < m; ++k) {
      samples.row(static_cast<Eigen::Index>(k)) = track.positions_mm.row(rows[k]);
      times[k] = static_cast<double>(first_frame + rows[k]) / rate_hz;
    }
    Result<PathSegmentation> seg = SegmentPath(samples, times, path_options);
    if (!seg.ok()) return seg.status();
    fit.repaired_segments += seg->repaired_segments;
    if (options.refine_path) {
      std::vector<double> w;
      if (!weights.empty()) {
        for (int64_t r : rows) w.push_back(weights[static_cast<size_t>(r)]);
      }
      Result<RefineReport> refined = RefinePath(samples, w, fit.noise.sigma_mm, fit.tolerance_mm, refine_options, &*seg);
      if (!refined.ok()) return refined.status();
      fit.refine.cost_before += refined->cost_before;
      fit.refine.cost_after += refined->cost_after;
      fit.refine.solver_iterations += refined->solver_iterations;
      fit.refine.reverted_segments += refined->reverted_segments;
      fit.refine.loop_reverted_segments += refined->loop_reverted_segments;
      fit.repaired_segments += refined->loop_reverted_segments;
    }
    fit.max_arc_ratio = std::max(fit.max_arc_ratio, seg->max_arc_ratio);
    MotionPath path(seg->path);
    // S: arc length at each sample's closest point, smoothed along the path, never decreasing.
    std::vector<double> s(m), closest(m);
    for (size_t k = 0; k < m; ++k) {
      closest[k] = path.arc_length().Length(CurveParameter{seg->segment_of[k], seg->t[k]});
    }
    if (options.forward_differenced_graph) {
      s = ForwardDifferencedDistance(samples);
      const double scale = s.back() > 0 ? path.Length() / s.back() : 0.0;
      for (double& v : s) v *= scale;
    } else {
      s = closest;
      const int w = static_cast<int>(std::lround(options.graph_smoothing_s * rate_hz));
      if (w > 0 && m > 2) {
        s = internal::SmoothQuadratic(times, s, w, 1.0 / rate_hz);
      }
      s = IsotonicRegression(s);
    }
    const double length = path.Length();
    for (double& v : s) v = std::clamp(v, 0.0, length);
    for (double& v : closest) v = std::clamp(v, 0.0, length);
    Result<MotionGraph> graph = [&]() -> Result<MotionGraph> {
      if (options.forward_differenced_graph) {
        fit.graph_keys += static_cast<int>(m);
        return MotionGraph::FromSamples(times, s);  // the paper's: a key per sample
      }
      // Few keys: start from the samples at Q's joints.
      std::vector<int> joints;
      for (size_t k = 0; k + 1 < m; ++k) {
        if (seg->segment_of[k + 1] != seg->segment_of[k]) joints.push_back(static_cast<int>(k));
      }
      const double tolerance =
          options.graph_tolerance_mm > 0 ? options.graph_tolerance_mm : options.graph_tolerance_sigmas * fit.noise.sigma_mm;
      GraphFitReport report;
      SpaceTimeReport space_time;
      Result<MotionGraph> fitted =
          FitGraphInSpaceTime(path, samples, times, s, closest, std::max(tolerance, 1e-6), joints, rules, &report, &space_time);
      fit.graph_keys += report.keys;
      fit.graph_max_error_mm = std::max(fit.graph_max_error_mm, report.max_error_mm);
      fit.pinned_samples += space_time.pinned_samples;
      fit.graph_speed_keys += space_time.speed_keys;
      fit.max_space_time_error_mm = std::max(fit.max_space_time_error_mm, space_time.max_error_mm);
      fit.space_time_misses += space_time.misses;
      fit.max_graph_speed_ratio = std::max(fit.max_graph_speed_ratio, space_time.max_speed_ratio);
      return fitted;
    }();
    if (!graph.ok()) return graph.status();
    Result<Motion> motion = Motion::Create(std::move(path), std::move(graph).value());
    if (!motion.ok()) return motion.status();
    fit.segments += motion->path().curve().SegmentCount();
    for (size_t k = 0; k < m; ++k) {
      const double d = seg->distance_mm[k];
      fit.residual_mm[rows[k]] = d;
      fit.max_error_mm = std::max(fit.max_error_mm, d);
      sum_sq += d * d;
      ++counted;
    }
    fit.pieces.push_back(FitPiece{FrameRange{rows.front(), rows.back()}, std::move(motion).value()});
  }
  fit.rms_error_mm = counted > 0 ? std::sqrt(sum_sq / static_cast<double>(counted)) : 0.0;
  return fit;
}

Eigen::MatrixX3d ResampleFit(const TrackFit& fit, const FrameTimes& frames) {
  std::vector<const Motion*> pieces;
  for (const FitPiece& piece : fit.pieces) pieces.push_back(&piece.motion);
  return ResamplePieces(pieces, frames);
}

}  // namespace mocap
