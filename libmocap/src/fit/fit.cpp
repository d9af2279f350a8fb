#include "mocap/fit/fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <utility>

#include "fit/local_quadratic.h"
#include "fit/projection.h"
#include "internal/number_text.h"
#include "mocap/fit/fit_graph.h"
#include "mocap/fit/isotonic.h"

namespace mocap {
namespace {

// A leaned Q (FitOptions::lean_fraction) is kept when it is shorter by more than this share.
constexpr double kLeanMargin = 1e-4;
// Beyond this, Q would have to meet almost nothing of the tolerance around the leaned samples.
constexpr double kMaxLeanFraction = 0.95;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A spike deviates from its neighbours' local fit more than this many times the median
// deviation of the samples within kOutlierContextRows rows (or five half windows) of it.
constexpr double kOutlierContextFactor = 6.0;
constexpr int64_t kOutlierContextRows = 15;
// ... and more than this many times the RMS distance of its neighbours from their own fit.
constexpr double kSpikeMisfitFactor = 6.0;

// The quadratic least-squares fit to (x, y) pairs (at least three) in powers of x - x0:
// row p holds the coefficients of (x - x0)^p.
Eigen::Matrix3d QuadraticAbout(const std::vector<double>& x, const std::vector<Eigen::Vector3d>& y,
                               double x0) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero(), rhs = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < x.size(); ++i) {
    const double d = x[i] - x0;
    const Eigen::Vector3d b(1, d, d * d);
    m += b * b.transpose();
    rhs += b * y[i].transpose();
  }
  return m.ldlt().solve(rhs);
}

// Value at x0 of the quadratic least-squares fit to (x, y) pairs (their mean for fewer
// than three).
Eigen::Vector3d QuadraticAt(const std::vector<double>& x, const std::vector<Eigen::Vector3d>& y,
                            double x0) {
  if (x.size() < 3) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& v : y) mean += v;
    return mean / static_cast<double>(y.size());
  }
  return QuadraticAbout(x, y, x0).row(0).transpose();
}

// Rows of a run longer than max_run (rows, sorted) dropped; a run goes on over one row that
// is not in `rows`. 0 keeps every run.
void DropLongRuns(int max_run, std::vector<int64_t>* rows) {
  if (max_run <= 0) return;
  std::vector<int64_t>& r = *rows;
  size_t kept = 0;
  for (size_t first = 0; first < r.size();) {
    size_t last = first;
    while (last + 1 < r.size() && r[last + 1] <= r[last] + 2) ++last;
    if (r[last] - r[first] + 1 <= static_cast<int64_t>(max_run)) {
      for (size_t c = first; c <= last; ++c) r[kept++] = r[c];
    }
    first = last + 1;
  }
  r.resize(kept);
}

// Rows whose sample sits far from the quadratic through its valid neighbours.
std::vector<int64_t> FindOutliers(const Track& track, double threshold_mm, double sigma_mm,
                                  double moved_mm, int half_window, int max_run) {
  const int64_t n = track.FrameCount();
  std::vector<double> x;
  std::vector<Eigen::Vector3d> y;
  // Distance of row i from the quadratic through its valid neighbours within half_window;
  // nothing when fewer than four remain, or fewer than two on a side.
  const std::vector<double> weights = internal::QuadraticCenterWeights(half_window, true);
  auto deviation = [&](int64_t i) -> std::optional<double> {
    if (i >= half_window && i + half_window < n) {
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
    for (int64_t k = std::max<int64_t>(0, i - half_window); k <= std::min(n - 1, i + half_window);
         ++k) {
      if (k == i || !track.IsValid(k)) continue;
      (k < i ? before : after) += 1;
      x.push_back(static_cast<double>(k));
      y.push_back(track.positions_mm.row(k).transpose());
    }
    // Only between neighbours: next to a gap or a take's end the quadratic would be
    // extrapolated, and in fast motion that misses a good sample by far more than a spike
    // (a foot next to a gap was taken for a spike and moved by a metre).
    if (x.size() < 4 || before < 2 || after < 2) return std::nullopt;
    return (QuadraticAt(x, y, static_cast<double>(i)) - track.positions_mm.row(i).transpose())
        .norm();
  };
  // The threshold also follows the motion: a sample is a candidate only when it deviates
  // from its neighbours' fit many times more than the samples around it do from theirs.
  // Fast stretches (a foot strike, a swing) miss a local quadratic by more than a fixed
  // threshold at every sample, and a fixed threshold flags them all; a spike stands out
  // from its own surroundings.
  std::vector<double> dev(static_cast<size_t>(n), kNaN);
  for (int64_t i = 0; i < n; ++i) {
    if (!track.IsValid(i)) continue;
    const std::optional<double> d = deviation(i);
    if (d) dev[static_cast<size_t>(i)] = *d;
  }
  // The surroundings' median deviation is at least what noise of sigma alone gives: the
  // deviation x_i - sum w_k x_(i+k) has sigma sqrt(1 + sum w_k^2) per axis, and the norm of
  // a 3D Gaussian has its median at 1.538 sigma. On a fit's output (smooth, but carrying
  // the capture's sigma, Track::capture_sigma_mm) the context is then the capture's, and a
  // second cleanup judges a sample as the first did.
  double sum_w2 = 0.0, sum_abs_w = 0.0;
  for (double w : weights) {
    sum_w2 += w * w;
    sum_abs_w += std::abs(w);
  }
  const double noise_median = 1.538 * std::sqrt(1.0 + sum_w2) * sigma_mm;
  // Samples a cleanup has already moved, each by at most moved_mm, can stand off their
  // neighbours' fit by (1 + sum |w_k|) moved_mm more than they did: a spike must stand out
  // by that much more (0 on a capture).
  const double margin = (1.0 + sum_abs_w) * moved_mm;
  // The statistics of the surroundings: on a capture the noise is in them, and sigma only
  // floors them; on a cleanup's output the fit took the noise out, and it is put back (in
  // quadrature) so that they are what they were on the capture.
  auto context = [&](double observed, double noise) {
    return moved_mm > 0 ? std::hypot(observed, noise) : std::max(observed, noise);
  };
  const int64_t around = std::max<int64_t>(kOutlierContextRows, 5 * half_window);
  std::vector<double> window;
  std::vector<int64_t> candidates;
  for (int64_t i = 0; i < n; ++i) {
    const double d = dev[static_cast<size_t>(i)] - margin;
    if (!(d > threshold_mm)) continue;
    window.clear();
    for (int64_t k = std::max<int64_t>(0, i - around); k <= std::min(n - 1, i + around); ++k) {
      const double v = dev[static_cast<size_t>(k)];
      if (k != i && std::isfinite(v)) window.push_back(v);
    }
    if (!window.empty()) {
      auto mid = window.begin() + static_cast<long>(window.size() / 2);
      std::nth_element(window.begin(), mid, window.end());
      if (!(d > kOutlierContextFactor * context(*mid, noise_median))) continue;
    }
    candidates.push_back(i);
  }
  // A spike also pulls its neighbours' fits, and stands out from how well the quadratic
  // explains its neighbours. Each candidate is judged again against the quadratic through
  // its nearest half_window valid neighbours on each side (within three half windows) that
  // are not left out: it must still miss it by the threshold, and by kSpikeMisfitFactor
  // times the neighbours' own RMS distance from it. At the onset of a fast move at a low
  // rate the quadratic explains the neighbours badly too: the quadratic is the wrong model
  // there, not the sample a spike. A candidate with too few neighbours cannot be judged and
  // is kept.
  const int64_t reach = 3 * static_cast<int64_t>(half_window);
  std::vector<char> is_spike(static_cast<size_t>(n), 0);
  auto judge = [&](int64_t i, const std::function<bool(int64_t)>& left_out) {
    x.clear();
    y.clear();
    for (int side : {-1, 1}) {
      int found = 0;
      for (int64_t k = i + side; k >= 0 && k < n && std::abs(k - i) <= reach && found < half_window;
           k += side) {
        if (!track.IsValid(k) || left_out(k)) continue;
        x.push_back(static_cast<double>(k));
        y.push_back(track.positions_mm.row(k).transpose());
        ++found;
      }
      if (found < 2) return false;
    }
    const Eigen::Matrix3d q = QuadraticAbout(x, y, static_cast<double>(i));
    const double d = (q.row(0).transpose() - track.positions_mm.row(i).transpose()).norm();
    double sum2 = 0.0;
    for (size_t j = 0; j < x.size(); ++j) {
      const double u = x[j] - static_cast<double>(i);
      sum2 += ((q.row(0) + u * q.row(1) + u * u * q.row(2)).transpose() - y[j]).squaredNorm();
    }
    // Noise of sigma alone leaves the m neighbours of a quadratic (3 parameters per axis)
    // at sqrt(3 (m - 3) / m) sigma RMS.
    const double m = static_cast<double>(x.size());
    const double misfit = context(std::sqrt(sum2 / m), sigma_mm * std::sqrt(3.0 * (m - 3.0) / m));
    // On a cleanup's output each neighbour may have moved by moved_mm toward its fit, so
    // the capture's neighbours missed theirs by up to that much more: the same margin.
    return d - margin > threshold_mm && d - margin > kSpikeMisfitFactor * (misfit + moved_mm);
  };
  auto stands_out = [&](int64_t p, int64_t q) {  // p before q: larger deviation, then earlier
    const double dp = dev[static_cast<size_t>(p)], dq = dev[static_cast<size_t>(q)];
    return dp > dq || (dp == dq && p < q);
  };
  std::vector<char> is_candidate(static_cast<size_t>(n), 0);
  for (int64_t i : candidates) is_candidate[static_cast<size_t>(i)] = 1;
  std::vector<int64_t> order = candidates;
  std::sort(order.begin(), order.end(), stands_out);
  // First the candidates from the largest down, each without the spikes found so far and
  // the candidates that stand out more than it: a sample next to a spike, a candidate only
  // because the spike pulled its fit, is then judged with its other neighbours and falls
  // below the threshold.
  for (int64_t i : order) {
    if (judge(i, [&](int64_t k) {
          return is_spike[static_cast<size_t>(k)] ||
                 (is_candidate[static_cast<size_t>(k)] && stands_out(k, i));
        })) {
      is_spike[static_cast<size_t>(i)] = 1;
    }
  }
  // Then the rest once more without any candidate (the rows of a glitch two or three rows
  // long were each judged with another of them in the fit), and every spike once more
  // without the others only, the least deviating first: a row confirmed only because its
  // near neighbours were left out is judged with them back.
  for (int64_t i : order) {
    if (!is_spike[static_cast<size_t>(i)] &&
        judge(i, [&](int64_t k) { return is_candidate[static_cast<size_t>(k)] != 0; })) {
      is_spike[static_cast<size_t>(i)] = 1;
    }
  }
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const int64_t i = *it;
    if (is_spike[static_cast<size_t>(i)] &&
        !judge(i, [&](int64_t k) { return is_spike[static_cast<size_t>(k)] != 0; })) {
      is_spike[static_cast<size_t>(i)] = 0;
    }
  }
  std::vector<int64_t> confirmed;
  for (int64_t i : candidates) {
    if (is_spike[static_cast<size_t>(i)]) confirmed.push_back(i);
  }
  // Runs longer than max_run rows are motion, not spikes (see FitOptions::max_spike_rows):
  // a seven-row move with one row that happened to fit is one run, not two of three.
  DropLongRuns(max_run, &confirmed);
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
  std::nth_element(positive.begin(), positive.begin() + static_cast<long>(positive.size() / 2),
                   positive.end());
  const double median = positive[positive.size() / 2];
  std::vector<double> w(static_cast<size_t>(track.FrameCount()), 1.0);
  for (Eigen::Index i = 0; i < track.residuals.size(); ++i) {
    const double r = track.residuals[i];
    if (r > median) w[static_cast<size_t>(i)] = std::max(0.05, (median / r) * (median / r));
  }
  return w;
}

// The samples moved towards their local smoothing (a quadratic in time over `window_s`
// each side, per axis), each by at most `reach_mm`: a Q within the rest of the tolerance
// of these is within the tolerance of the samples, and nearer the motion under the noise.
Eigen::MatrixX3d LeanTowardsSmooth(const Eigen::MatrixX3d& samples,
                                   const std::vector<double>& times, double rate_hz,
                                   double window_s, double reach_mm) {
  const int w = std::max(2, static_cast<int>(std::lround(window_s * rate_hz)));
  Eigen::MatrixX3d leaned = samples;
  std::vector<double> values(times.size());
  Eigen::MatrixX3d smooth(samples.rows(), 3);
  for (int axis = 0; axis < 3; ++axis) {
    for (size_t k = 0; k < values.size(); ++k)
      values[k] = samples(static_cast<Eigen::Index>(k), axis);
    const std::vector<double> s = internal::SmoothQuadratic(times, values, w, 1.0 / rate_hz);
    for (size_t k = 0; k < s.size(); ++k) smooth(static_cast<Eigen::Index>(k), axis) = s[k];
  }
  for (Eigen::Index k = 0; k < samples.rows(); ++k) {
    Eigen::RowVector3d d = smooth.row(k) - samples.row(k);
    const double n = d.norm();
    if (!(n <= reach_mm)) d *= n > 0 ? reach_mm / n : 0.0;
    leaned.row(k) = samples.row(k) + d;
  }
  return leaned;
}

// Q's length (each segment as a 16-chord polyline): what following the noise inflates.
double PathLength(const PathSegmentation& seg) {
  constexpr int kChords = 16;
  double length = 0.0;
  for (const Bezier3& b : seg.path.segments()) {
    Eigen::Vector3d before = b.Evaluate(0.0);
    for (int j = 1; j <= kChords; ++j) {
      const Eigen::Vector3d now = b.Evaluate(static_cast<double>(j) / kChords);
      length += (now - before).norm();
      before = now;
    }
  }
  return length;
}

}  // namespace

std::vector<double> ForwardDifferencedDistance(const Eigen::MatrixX3d& p) {
  std::vector<double> s(static_cast<size_t>(p.rows()), 0.0);
  for (Eigen::Index i = 1; i < p.rows(); ++i)
    s[static_cast<size_t>(i)] = s[static_cast<size_t>(i - 1)] + (p.row(i) - p.row(i - 1)).norm();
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
  // The floors: rounding to a step q is uniform noise of q / sqrt(12) per axis; a track
  // that is already a fit's output carries the noise of the capture it came from.
  const double floor = std::max(
      {options.noise_floor_mm, track.quantum_mm / std::sqrt(12.0), track.capture_sigma_mm});
  if (r.noise.sigma_mm < floor) {
    r.noise.sigma_mm = floor;
    r.noise.axis_sigma_mm = r.noise.axis_sigma_mm.cwiseMax(floor);
  }
  const long valid = static_cast<long>(track.ValidCount());
  r.tolerance_mm =
      options.tolerance_mm > 0 ? options.tolerance_mm : AutomaticTolerance(r.noise.sigma_mm, valid);
  r.threshold_mm = std::max(
      {options.outlier_sigmas * r.noise.sigma_mm, 3.0 * r.tolerance_mm, options.outlier_min_mm});
  if (options.remove_outliers) {
    // A cleanup's output (it records the capture's sigma) moved each sample by at most
    // the tolerance the capture's sigma gives (the automatic one: this cleanup's
    // --tolerance-mm says nothing of the first's).
    const double moved =
        track.capture_sigma_mm > 0 ? AutomaticTolerance(track.capture_sigma_mm, valid) : 0.0;
    r.outliers = FindOutliers(track, r.threshold_mm, r.noise.sigma_mm, moved,
                              std::max(3, options.path.anchor_half_window), options.max_spike_rows);
  }
  return r;
}

Status FitOptions::Validate() const {
  if (!(lean_fraction >= 0.0 && lean_fraction <= kMaxLeanFraction)) {
    return Status(ErrorCode::kInvalidArgument,
                  "lean_fraction must be in [0, " + internal::NumberText(kMaxLeanFraction) + "]");
  }
  if (!(lean_window_s > 0.0 && lean_window_s <= 10.0)) {
    return Status(ErrorCode::kInvalidArgument, "lean_window_s must be in (0, 10] s");
  }
  return Status::Ok();
}

namespace {

// The kept rows (valid, not outliers) in pieces: runs whose gaps are at most max_gap_s.
std::vector<std::vector<int64_t>> PieceRows(const Track& track,
                                            const std::vector<int64_t>& outliers, double max_gap_s,
                                            double rate_hz) {
  const int64_t n = track.FrameCount();
  std::vector<char> keep(static_cast<size_t>(n), 0);
  for (int64_t i = 0; i < n; ++i) keep[static_cast<size_t>(i)] = track.IsValid(i) ? 1 : 0;
  for (int64_t r : outliers) keep[static_cast<size_t>(r)] = 0;
  // Capped at the track's length first: a huge max_gap_s (1e300) must not overflow the cast.
  const int64_t max_gap_frames = static_cast<int64_t>(
      std::floor(std::min(max_gap_s * rate_hz, static_cast<double>(n)) + 1e-9));
  std::vector<std::vector<int64_t>> pieces;
  int64_t last_kept = -1;
  for (int64_t i = 0; i < n; ++i) {
    if (!keep[static_cast<size_t>(i)]) continue;
    if (last_kept < 0 || i - last_kept - 1 > max_gap_frames) pieces.emplace_back();
    pieces.back().push_back(i);
    last_kept = i;
  }
  return pieces;
}

// What every piece of one track is fitted with.
struct PieceRules {
  const FitOptions& options;
  double rate_hz = 0.0;
  double sigma_mm = 0.0;
  double tolerance_mm = 0.0;
  SegmentPathOptions path;
  RefinePathOptions refine;
  SpaceTimeRules space_time;
  std::vector<double> weights;  // per row of the track; empty: all 1
};

PieceRules MakePieceRules(const Track& track, double rate_hz, const FitOptions& options,
                          const TrackFit& fit) {
  PieceRules r{options, rate_hz, fit.noise.sigma_mm, fit.tolerance_mm, options.path, options.refine,
               {},      {}};
  r.path.tolerance_mm = fit.tolerance_mm;
  // Without the refinement, segments must also leave residuals that look like the noise
  // (see SegmentPathOptions::noise_sigma_mm) when the tolerance is automatic. The global
  // refinement removes the bias that test guards against, with fewer segments and closer
  // to the truth (measured in tests/fit_test.cpp), so with it the test stays off.
  if (r.path.noise_sigma_mm == 0.0 && options.tolerance_mm <= 0 && !options.refine_path) {
    r.path.noise_sigma_mm = fit.noise.sigma_mm;
  }
  // The refinement keeps the segmentation's rule between samples.
  r.refine.max_arc_ratio = r.path.max_arc_ratio;
  r.space_time.position_guarantee =
      options.position_guarantee && !options.forward_differenced_graph;
  r.space_time.tolerance_mm = fit.tolerance_mm;
  r.space_time.speed_ratio = options.forward_differenced_graph ? 0.0 : options.graph_speed_ratio;
  if (options.residual_weights) r.weights = ResidualWeights(track);
  return r;
}

// One piece's samples, their times and weights.
struct PieceSamples {
  Eigen::MatrixX3d positions;
  std::vector<double> times;
  std::vector<double> weights;  // empty: all 1
};

PieceSamples GatherPiece(const Track& track, const std::vector<int64_t>& rows, int64_t first_frame,
                         const PieceRules& rules) {
  const size_t m = rows.size();
  PieceSamples p{Eigen::MatrixX3d(static_cast<Eigen::Index>(m), 3), std::vector<double>(m), {}};
  for (size_t k = 0; k < m; ++k) {
    p.positions.row(static_cast<Eigen::Index>(k)) = track.positions_mm.row(rows[k]);
    p.times[k] = static_cast<double>(first_frame + rows[k]) / rules.rate_hz;
  }
  if (!rules.weights.empty()) {
    for (int64_t r : rows) p.weights.push_back(rules.weights[static_cast<size_t>(r)]);
  }
  return p;
}

struct PathFit {
  PathSegmentation seg;
  RefineReport refine;
};

// Q through `targets` within `tolerance_mm` of them, refined; then measured against the
// piece's samples themselves.
Result<PathFit> FitPiecePath(const PieceRules& rules, const PieceSamples& piece,
                             const Eigen::MatrixX3d& targets, double tolerance_mm) {
  SegmentPathOptions o = rules.path;
  o.tolerance_mm = tolerance_mm;
  Result<PathSegmentation> seg = SegmentPath(targets, piece.times, o);
  if (!seg.ok()) return seg.status();
  PathFit out{std::move(seg).value(), {}};
  if (rules.options.refine_path) {
    Result<RefineReport> refined =
        RefinePath(targets, piece.weights, rules.sigma_mm, tolerance_mm, rules.refine, &out.seg);
    if (!refined.ok()) return refined.status();
    out.refine = *refined;
  }
  if (&targets != &piece.positions && piece.positions.rows() > 1) {
    // What the report says of Q is said of the samples, not of the leaned targets.
    const std::vector<Bezier3>& segments = out.seg.path.segments();
    out.seg.max_error_mm = internal::MeasureDistances(segments, piece.positions, out.seg.segment_of,
                                                      &out.seg.t, &out.seg.distance_mm);
    const std::vector<PowerCubic> power(segments.begin(), segments.end());
    const std::vector<double> ratio = internal::BetweenSampleRatios(
        power, segments, piece.positions, out.seg.segment_of, out.seg.t, rules.tolerance_mm);
    out.seg.max_arc_ratio = *std::max_element(ratio.begin(), ratio.end());
  }
  return out;
}

// Q for a piece: through the samples, or, with a tolerance the user gave, through the
// samples leaned towards their smoothing when that Q is shorter (FitOptions::lean_fraction).
Result<PathFit> ChoosePiecePath(const PieceRules& rules, const PieceSamples& piece) {
  const FitOptions& options = rules.options;
  Result<PathFit> chosen = FitPiecePath(rules, piece, piece.positions, rules.tolerance_mm);
  if (!chosen.ok()) return chosen.status();
  if (options.lean_fraction > 0 && options.tolerance_mm > 0 && piece.positions.rows() > 4) {
    const Eigen::MatrixX3d leaned =
        LeanTowardsSmooth(piece.positions, piece.times, rules.rate_hz, options.lean_window_s,
                          options.lean_fraction * rules.tolerance_mm);
    Result<PathFit> lean =
        FitPiecePath(rules, piece, leaned, (1.0 - options.lean_fraction) * rules.tolerance_mm);
    if (!lean.ok()) return lean.status();
    const double lean_length = PathLength(lean->seg), length = PathLength(chosen->seg);
    if (lean_length < (1.0 - kLeanMargin) * length) chosen = std::move(lean);
  }
  return chosen;
}

void AddPathReport(const PathFit& chosen, bool refined, TrackFit* fit) {
  fit->repaired_segments += chosen.seg.repaired_segments;
  if (refined) {
    const RefineReport& r = chosen.refine;
    fit->refine.cost_before += r.cost_before;
    fit->refine.cost_after += r.cost_after;
    fit->refine.solver_iterations += r.solver_iterations;
    fit->refine.reverted_segments += r.reverted_segments;
    fit->refine.loop_reverted_segments += r.loop_reverted_segments;
    fit->refine.termination = r.termination;
    fit->refine.solver_message = r.solver_message;
    fit->repaired_segments += r.loop_reverted_segments;
  }
  fit->max_arc_ratio = std::max(fit->max_arc_ratio, chosen.seg.max_arc_ratio);
}

// S for a piece on its path: arc length at each sample's closest point, smoothed along the
// path, never decreasing, fitted with few keys under the space-time rules (or the paper's
// forward-differenced S, a key per sample).
Result<MotionGraph> FitPieceGraph(const PieceRules& rules, const PieceSamples& piece,
                                  const PathSegmentation& seg, const MotionPath& path,
                                  TrackFit* fit) {
  const FitOptions& options = rules.options;
  const size_t m = piece.times.size();
  std::vector<double> s(m), closest(m);
  for (size_t k = 0; k < m; ++k) {
    closest[k] = path.arc_length().Length(CurveParameter{seg.segment_of[k], seg.t[k]});
  }
  if (options.forward_differenced_graph) {
    s = ForwardDifferencedDistance(piece.positions);
    const double scale = s.back() > 0 ? path.Length() / s.back() : 0.0;
    for (double& v : s) v *= scale;
  } else {
    s = closest;
    const int w = static_cast<int>(std::lround(options.graph_smoothing_s * rules.rate_hz));
    if (w > 0 && m > 2) {
      s = internal::SmoothQuadratic(piece.times, s, w, 1.0 / rules.rate_hz);
    }
    s = IsotonicRegression(s);
  }
  const double length = path.Length();
  for (double& v : s) v = std::clamp(v, 0.0, length);
  for (double& v : closest) v = std::clamp(v, 0.0, length);
  if (options.forward_differenced_graph) {
    fit->graph_keys += static_cast<int>(m);
    return MotionGraph::FromSamples(piece.times, s);  // the paper's: a key per sample
  }
  // Few keys: start from the samples at Q's joints.
  std::vector<int> joints;
  for (size_t k = 0; k + 1 < m; ++k) {
    if (seg.segment_of[k + 1] != seg.segment_of[k]) joints.push_back(static_cast<int>(k));
  }
  const double tolerance = options.graph_tolerance_mm > 0
                               ? options.graph_tolerance_mm
                               : options.graph_tolerance_sigmas * fit->noise.sigma_mm;
  GraphFitReport report;
  SpaceTimeReport space_time;
  Result<MotionGraph> fitted =
      FitGraphInSpaceTime(path, piece.positions, piece.times, s, closest, std::max(tolerance, 1e-6),
                          joints, rules.space_time, &report, &space_time);
  fit->graph_keys += report.keys;
  fit->graph_max_error_mm = std::max(fit->graph_max_error_mm, report.max_error_mm);
  fit->pinned_samples += space_time.pinned_samples;
  fit->graph_speed_keys += space_time.speed_keys;
  fit->max_space_time_error_mm = std::max(fit->max_space_time_error_mm, space_time.max_error_mm);
  fit->space_time_misses += space_time.misses;
  fit->max_graph_speed_ratio = std::max(fit->max_graph_speed_ratio, space_time.max_speed_ratio);
  return fitted;
}

}  // namespace

Result<TrackFit> FitTrack(const Track& track, double rate_hz, int64_t first_frame,
                          const FitOptions& options) {
  if (!(rate_hz > 0)) return Status(ErrorCode::kInvalidArgument, "frame rate must be positive");
  if (Status valid = options.Validate(); !valid.ok()) return valid;
  TrackFit fit;
  fit.residual_mm = Eigen::VectorXd::Constant(track.FrameCount(), kNaN);
  SpikeSearch spikes = FindSpikes(track, options);
  fit.noise = spikes.noise;
  fit.tolerance_mm = spikes.tolerance_mm;
  fit.outliers = std::move(spikes.outliers);
  // A tolerance the jitter does not allow: Q and S still keep their rules between samples
  // (no loops, no jumps), so the samples P cannot reach without them are counted instead.
  fit.low_tolerance_mm = options.low_tolerance_sigmas * fit.noise.sigma_mm;
  fit.low_tolerance = fit.tolerance_mm < fit.low_tolerance_mm;
  const PieceRules rules = MakePieceRules(track, rate_hz, options, fit);
  double sum_sq = 0;
  long counted = 0;
  for (const std::vector<int64_t>& rows :
       PieceRows(track, fit.outliers, options.max_gap_s, rate_hz)) {
    if (rows.size() < 2) continue;  // a lone sample makes no motion
    const PieceSamples piece = GatherPiece(track, rows, first_frame, rules);
    Result<PathFit> chosen = ChoosePiecePath(rules, piece);
    if (!chosen.ok()) return chosen.status();
    AddPathReport(*chosen, options.refine_path, &fit);
    const PathSegmentation& seg = chosen->seg;
    MotionPath path(seg.path);
    Result<MotionGraph> graph = FitPieceGraph(rules, piece, seg, path, &fit);
    if (!graph.ok()) return graph.status();
    Result<Motion> motion = Motion::Create(std::move(path), std::move(graph).value());
    if (!motion.ok()) return motion.status();
    fit.segments += motion->path().curve().SegmentCount();
    for (size_t k = 0; k < rows.size(); ++k) {
      const double d = seg.distance_mm[k];
      fit.residual_mm[rows[k]] = d;
      fit.max_error_mm = std::max(fit.max_error_mm, d);
      sum_sq += d * d;
      ++counted;
    }
    fit.pieces.push_back(
        FitPiece{FrameRange{rows.front(), rows.back()}, std::move(motion).value()});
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
