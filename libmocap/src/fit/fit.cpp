#include "mocap/fit/fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "fit/local_quadratic.h"
#include "fit/outliers.h"
#include "fit/projection.h"
#include "fit/sample_ranges.h"
#include "internal/number_text.h"
#include "mocap/fit/fit_graph.h"
#include "mocap/fit/isotonic.h"
#include "mocap/take/limits.h"

namespace mocap {
namespace {

// A leaned Q (FitOptions::lean_fraction) is kept when it is shorter by more than this share.
constexpr double kLeanMargin = 1e-4;
// Beyond this, Q would have to meet almost nothing of the tolerance around the leaned samples.
constexpr double kMaxLeanFraction = 0.95;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
  if (options.noise_sigma_mm) {
    r.noise.sigma_mm = *options.noise_sigma_mm;
    r.noise.axis_sigma_mm.setConstant(*options.noise_sigma_mm);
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
  r.tolerance_mm = options.tolerance_mm.value_or(AutomaticTolerance(r.noise.sigma_mm, valid));
  r.threshold_mm = std::max(
      {options.outlier_sigmas * r.noise.sigma_mm, 3.0 * r.tolerance_mm, options.outlier_min_mm});
  if (options.remove_outliers) {
    // A cleanup's output (it records the capture's sigma) moved each sample by at most
    // the tolerance the capture's sigma gives (the automatic one: this cleanup's
    // --tolerance-mm says nothing of the first's).
    r.moved_mm =
        track.capture_sigma_mm > 0 ? AutomaticTolerance(track.capture_sigma_mm, valid) : 0.0;
    r.outliers = internal::FindOutliers(track, r.threshold_mm, r.noise.sigma_mm, r.moved_mm,
                                        std::max(3, options.path.anchor_half_window),
                                        options.max_spike_rows);
  }
  return r;
}

Status FitOptions::Validate() const {
  auto invalid = [](const std::string& what) { return Status(ErrorCode::kInvalidArgument, what); };
  auto finite_at_least = [](double v, double low) { return v >= low && std::isfinite(v); };
  auto given_positive = [](const std::optional<double>& v) {
    return !v || (*v > 0 && std::isfinite(*v));
  };
  if (!given_positive(tolerance_mm))
    return invalid("tolerance_mm, when given, must be a finite positive number of mm");
  if (!finite_at_least(max_gap_s, 0.0))
    return invalid("max_gap_s must be a finite number of seconds, >= 0");
  if (!finite_at_least(outlier_sigmas, 0.0)) return invalid("outlier_sigmas must be finite, >= 0");
  if (!finite_at_least(outlier_min_mm, 0.0)) return invalid("outlier_min_mm must be finite, >= 0");
  if (max_spike_rows < 0 || max_spike_rows > 1000)
    return invalid("max_spike_rows must be from 0 (any run) to 1000");
  if (!(noise_floor_mm >= 0.0 && noise_floor_mm <= kMaxCaptureSigmaMm))
    return invalid("noise_floor_mm must be from 0 to " + internal::NumberText(kMaxCaptureSigmaMm) +
                   " mm");
  if (!given_positive(noise_sigma_mm))
    return invalid("noise_sigma_mm, when given, must be a finite positive number of mm");
  if (!finite_at_least(graph_smoothing_s, 0.0))
    return invalid("graph_smoothing_s must be a finite number of seconds, >= 0");
  if (!given_positive(graph_tolerance_mm))
    return invalid("graph_tolerance_mm, when given, must be a finite positive number of mm");
  if (!(graph_tolerance_sigmas > 0) || !std::isfinite(graph_tolerance_sigmas))
    return invalid("graph_tolerance_sigmas must be a finite positive number");
  if (!(lean_fraction >= 0.0 && lean_fraction <= kMaxLeanFraction)) {
    return invalid("lean_fraction must be in [0, " + internal::NumberText(kMaxLeanFraction) + "]");
  }
  if (!(lean_window_s > 0.0 && lean_window_s <= 10.0))
    return invalid("lean_window_s must be in (0, 10] s");
  if (!finite_at_least(graph_speed_ratio, 0.0))
    return invalid("graph_speed_ratio must be finite, >= 0 (0 turns the check off)");
  if (!finite_at_least(low_tolerance_sigmas, 0.0))
    return invalid("low_tolerance_sigmas must be finite, >= 0");
  if (Status s = path.Validate(); !s.ok()) return invalid("path: " + s.message());
  if (Status s = refine.Validate(); !s.ok()) return invalid("refine: " + s.message());
  if (Status s = merge.Validate(); !s.ok()) return invalid("merge: " + s.message());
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
  SpaceTimeOptions space_time;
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
  if (!r.path.noise_sigma_mm && options.segment_noise_test && !options.tolerance_mm &&
      !options.refine_path && fit.noise.sigma_mm > 0) {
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
    RefinePathOptions refine = rules.refine;
    refine.tolerance_mm = tolerance_mm;
    if (rules.sigma_mm > 0) refine.noise_sigma_mm = rules.sigma_mm;
    Result<RefinedPath> refined = RefinePath(targets, std::move(out.seg), piece.weights, refine);
    if (!refined.ok()) return refined.status();
    out.seg = std::move(refined->segmentation);
    out.refine = std::move(refined->report);
  }
  if (rules.options.merge_path && rules.options.tolerance_mm) {
    MergeSegmentsOptions merge = rules.options.merge;
    merge.tolerance_mm = tolerance_mm;
    merge.max_arc_ratio = o.max_arc_ratio;
    merge.max_handle_ratio = o.max_handle_ratio;
    if (Result<MergeReport> merged = MergeSegments(targets, merge, &out.seg); !merged.ok())
      return merged.status();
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
  if (options.lean_fraction > 0 && options.tolerance_mm && piece.positions.rows() > 4) {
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
  internal::ForEachSampleRange(m, [&](size_t first, size_t last) {
    for (size_t k = first; k < last; ++k)
      closest[k] = path.arc_length().Length(CurveParameter{seg.segment_of[k], seg.t[k]});
  });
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
  const double tolerance =
      options.graph_tolerance_mm.value_or(options.graph_tolerance_sigmas * fit->noise.sigma_mm);
  SpaceTimeOptions space_time_options = rules.space_time;
  space_time_options.graph.tolerance_mm = std::max(tolerance, 1e-6);
  Result<SpaceTimeFit> fitted = FitGraphInSpaceTime(path, piece.positions, piece.times, s, closest,
                                                    joints, space_time_options);
  if (!fitted.ok()) return fitted.status();
  const GraphFitReport& report = fitted->report;
  const SpaceTimeReport& space_time = fitted->space_time;
  fit->graph_keys += report.keys;
  fit->graph_max_error_mm = std::max(fit->graph_max_error_mm, report.max_error_mm);
  fit->pinned_samples += space_time.pinned_samples;
  fit->graph_speed_keys += space_time.speed_keys;
  fit->max_space_time_error_mm = std::max(fit->max_space_time_error_mm, space_time.max_error_mm);
  fit->space_time_misses += space_time.misses;
  fit->max_graph_speed_ratio = std::max(fit->max_graph_speed_ratio, space_time.max_speed_ratio);
  return std::move(fitted->graph);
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
