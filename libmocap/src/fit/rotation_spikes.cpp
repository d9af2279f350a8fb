#include "mocap/fit/rotation_spikes.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "mocap/fit/rotation_noise.h"

namespace mocap {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

Status Invalid(const std::string& what) {
  return Status(ErrorCode::kInvalidArgument, "rotation spike options: " + what);
}

Eigen::Quaterniond FromWxyz(const Eigen::Vector4d& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

Eigen::Vector4d ToWxyzVector(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

// exp of a rotation vector in degrees.
Eigen::Quaterniond FromRotationVector(const Eigen::Vector3d& v_deg) {
  const double angle = v_deg.norm() / kRadToDeg;
  if (angle == 0.0) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v_deg / v_deg.norm()));
}

// The least-squares quadratic in time through rotation vectors (one per row of `v`, at
// `t`): its value at `at`, and the RMS distance of the points from it.
struct QuadraticFit {
  Eigen::Matrix3d coefficients;  // rows: constant, linear, quadratic
  double rms = 0.0;
  Eigen::Vector3d At(double t) const {
    return (coefficients.row(0) + t * coefficients.row(1) + t * t * coefficients.row(2))
        .transpose();
  }
};

// At most `neighbours` (50) rows a side: the points of a fit live on the stack.
constexpr int kMaxPoints = 100;
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::ColMajor, kMaxPoints, 3>;

QuadraticFit FitQuadratic(const std::array<double, kMaxPoints>& t, const Points& v) {
  // The normal equations (at most a few dozen points a few rows apart: well conditioned).
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero(), atv = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    const double ti = t[static_cast<size_t>(i)];
    const Eigen::Vector3d a(1.0, ti, ti * ti);
    ata += a * a.transpose();
    atv += a * v.row(i);
  }
  QuadraticFit fit;
  fit.coefficients = ata.ldlt().solve(atv);
  double sum2 = 0.0;
  for (Eigen::Index i = 0; i < v.rows(); ++i)
    sum2 += (fit.At(t[static_cast<size_t>(i)]) - v.row(i).transpose()).squaredNorm();
  fit.rms = std::sqrt(sum2 / static_cast<double>(v.rows()));
  return fit;
}

// The rotation angle between two unit quaternions (degrees).
double AngleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond d = a.conjugate() * b;
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w())) * kRadToDeg;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  return v[m];
}

// What the steps share: the track, which rows are usable as neighbours, the options.
class SpikeFinder {
 public:
  SpikeFinder(const Eigen::MatrixX4d& q, const RotationSpikeOptions& o) : q_(q), o_(o) {}

  bool Valid(Eigen::Index i) const { return q_.row(i).allFinite(); }
  Eigen::Quaterniond At(Eigen::Index i) const {
    return FromWxyz(Eigen::Vector4d(q_.row(i).transpose()));
  }

  // The nearest `neighbours` valid rows before `first` and after `last` that `excluded`
  // does not hold, within max_neighbour_rows; empty when either side has fewer than two.
  // (A buffer of the finder's, valid until the next call.)
  const std::vector<Eigen::Index>& Neighbours(Eigen::Index first, Eigen::Index last,
                                              const std::vector<char>& excluded) const {
    std::vector<Eigen::Index>& rows = rows_;
    rows.clear();
    int left = 0, right = 0;
    for (Eigen::Index i = first - 1; i >= 0 && first - i <= o_.max_neighbour_rows; --i) {
      if (left == o_.neighbours) break;
      if (!Valid(i) || excluded[static_cast<size_t>(i)]) continue;
      rows.push_back(i);
      ++left;
    }
    for (Eigen::Index i = last + 1; i < q_.rows() && i - last <= o_.max_neighbour_rows; ++i) {
      if (right == o_.neighbours) break;
      if (!Valid(i) || excluded[static_cast<size_t>(i)]) continue;
      rows.push_back(i);
      ++right;
    }
    if (left < 2 || right < 2) rows.clear();
    return rows;
  }

  // The quadratic through `rows` in the chart around row `centre`, time in rows from it.
  // The rotation vectors of the last centre's chart are kept (the fits of one sample share
  // them).
  QuadraticFit FitAround(Eigen::Index centre, const std::vector<Eigen::Index>& rows) const {
    const Eigen::Quaterniond c = At(centre).conjugate();
    if (centre != cached_centre_) {
      cached_centre_ = centre;
      cache_have_.assign(cache_have_.size(), 0);
    }
    const Eigen::Index reach = static_cast<Eigen::Index>(cache_have_.size() / 2);
    Points v(static_cast<Eigen::Index>(rows.size()), 3);
    std::array<double, kMaxPoints> t;
    for (size_t i = 0; i < rows.size(); ++i) {
      const Eigen::Index d = rows[i] - centre;
      if (d >= -reach && d <= reach) {
        const size_t slot = static_cast<size_t>(d + reach);
        if (!cache_have_[slot]) {
          cache_v_[slot] = RotationVectorDeg(ToWxyzVector(c * At(rows[i])));
          cache_have_[slot] = 1;
        }
        v.row(static_cast<Eigen::Index>(i)) = cache_v_[slot].transpose();
      } else {
        v.row(static_cast<Eigen::Index>(i)) =
            RotationVectorDeg(ToWxyzVector(c * At(rows[i]))).transpose();
      }
      t[i] = static_cast<double>(d);
    }
    return FitQuadratic(t, v);
  }

 private:
  const Eigen::MatrixX4d& q_;
  const RotationSpikeOptions& o_;
  mutable std::vector<Eigen::Index> rows_;
  mutable Eigen::Index cached_centre_ = -1;
  // Slots for the rows within max_neighbour_rows + max_spike_rows of the centre.
  mutable std::vector<Eigen::Vector3d> cache_v_ = std::vector<Eigen::Vector3d>(
      static_cast<size_t>(2 * (o_.max_neighbour_rows + o_.max_spike_rows) + 1));
  mutable std::vector<char> cache_have_ = std::vector<char>(cache_v_.size(), 0);
};

// run(first, last) for each maximal run of set rows of `mask`, in order. A run is found
// before it is handed on, so `run` may clear its own rows.
template <typename Run>
void ForEachRun(const std::vector<char>& mask, const Run& run) {
  const Eigen::Index n = static_cast<Eigen::Index>(mask.size());
  for (Eigen::Index first = 0; first < n;) {
    if (!mask[static_cast<size_t>(first)]) {
      ++first;
      continue;
    }
    Eigen::Index last = first;
    while (last + 1 < n && mask[static_cast<size_t>(last + 1)]) ++last;
    run(first, last);
    first = last + 1;
  }
}

}  // namespace

Status RotationSpikeOptions::Validate() const {
  if (!(outlier_sigmas > 0.0) || !std::isfinite(outlier_sigmas))
    return Invalid("outlier_sigmas must be a finite number above 0");
  if (!(outlier_min_deg >= 0.0) || !std::isfinite(outlier_min_deg))
    return Invalid("outlier_min_deg must be a finite angle, >= 0");
  if (!(local_factor >= 0.0) || !std::isfinite(local_factor))
    return Invalid("local_factor must be finite, >= 0");
  if (local_half_window < 1 || local_half_window > 10000)
    return Invalid("local_half_window must be from 1 to 10000 rows");
  if (neighbours < 2 || neighbours > 50) return Invalid("neighbours must be from 2 to 50");
  if (max_neighbour_rows < neighbours || max_neighbour_rows > 10000)
    return Invalid("max_neighbour_rows must be from neighbours to 10000 rows");
  if (!(rms_factor >= 0.0) || !std::isfinite(rms_factor))
    return Invalid("rms_factor must be finite, >= 0");
  if (max_spike_rows < 1 || max_spike_rows > 10)
    return Invalid("max_spike_rows must be from 1 to 10");
  if (noise_sigma_deg && (!(*noise_sigma_deg >= 0.0) || !std::isfinite(*noise_sigma_deg)))
    return Invalid("noise_sigma_deg must be a finite angle, >= 0 (or empty: measured)");
  if (!(noise_floor_deg >= 0.0) || !std::isfinite(noise_floor_deg))
    return Invalid("noise_floor_deg must be a finite angle, >= 0");
  return Status::Ok();
}

namespace {

// `q` normalised and sign-continuous in place (NaN rows stay gaps); an error for a row of
// norm 0.
Status MakeSignContinuous(Eigen::MatrixX4d* q) {
  Eigen::Vector4d previous = Eigen::Vector4d::Zero();
  for (Eigen::Index i = 0; i < q->rows(); ++i) {
    Eigen::Vector4d r = q->row(i).transpose();
    if (!r.allFinite()) {
      q->row(i).setConstant(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    if (!(r.norm() > 0.0)) {
      return Status(ErrorCode::kInvalidArgument,
                    "rotation spikes: row " + std::to_string(i) + " is not a rotation (norm 0)");
    }
    r.normalize();
    if (r.dot(previous) < 0.0) r = -r;
    q->row(i) = r.transpose();
    previous = r;
  }
  return Status::Ok();
}

// Every sample's deviation from its neighbours' quadratic (out->deviation_deg): the largest
// over the runs of up to max_spike_rows rows that hold it, each left out (so the rows of a
// run do not hide one another). `alone`: the deviation with the sample alone left out, the
// local scale (a run of spikes inflates it at fewer rows around it). The longer runs are
// tried only near a sample whose `alone` passes a quarter of the track-wide threshold: the
// end rows of a glitch stand out by more than that even where its middle rows hide each
// other. `judged`: the rows that had neighbours to be judged by.
void MeasureDeviations(const SpikeFinder& finder, const RotationSpikeOptions& options,
                       RotationSpikes* out, Eigen::VectorXd* alone, std::vector<char>* judged) {
  const Eigen::Index n = out->deviation_deg.size();
  const std::vector<char> none(static_cast<size_t>(n), 0);
  judged->assign(static_cast<size_t>(n), 0);
  *alone = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!finder.Valid(k)) continue;
    if (const std::vector<Eigen::Index>& rows = finder.Neighbours(k, k, none); !rows.empty()) {
      (*alone)[k] = finder.FitAround(k, rows).At(0.0).norm();
      out->deviation_deg[k] = (*alone)[k];
      (*judged)[static_cast<size_t>(k)] = 1;
    }
  }
  const double gate = 0.25 * out->threshold_deg;
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!finder.Valid(k)) continue;
    const Eigen::Index lo = std::max<Eigen::Index>(0, k - options.max_spike_rows + 1),
                       hi = std::min<Eigen::Index>(n - 1, k + options.max_spike_rows - 1);
    if (!(alone->segment(lo, hi - lo + 1).maxCoeff() > gate)) continue;
    for (Eigen::Index length = 2; length <= options.max_spike_rows; ++length) {
      for (Eigen::Index first = k - length + 1; first <= k; ++first) {
        if (first < 0 || first + length > n) continue;
        const std::vector<Eigen::Index>& rows = finder.Neighbours(first, first + length - 1, none);
        if (rows.empty()) continue;
        out->deviation_deg[k] =
            std::max(out->deviation_deg[k], finder.FitAround(k, rows).At(0.0).norm());
        (*judged)[static_cast<size_t>(k)] = 1;
      }
    }
  }
}

// The threshold at each row (out->row_threshold_deg, and returned), and in `candidate` the
// rows beyond it.
std::vector<double> RowThresholds(const RotationSpikeOptions& options, const Eigen::VectorXd& alone,
                                  const std::vector<char>& judged, RotationSpikes* out,
                                  std::vector<char>* candidate) {
  const Eigen::Index n = out->deviation_deg.size();
  std::vector<double> threshold(static_cast<size_t>(n), out->threshold_deg);
  out->row_threshold_deg = Eigen::VectorXd::Constant(n, out->threshold_deg);
  candidate->assign(static_cast<size_t>(n), 0);
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!judged[static_cast<size_t>(k)] || !(out->deviation_deg[k] > out->threshold_deg)) continue;
    if (options.local_factor > 0.0) {
      std::vector<double> around;
      const Eigen::Index lo = std::max<Eigen::Index>(0, k - options.local_half_window),
                         hi = std::min<Eigen::Index>(n - 1, k + options.local_half_window);
      for (Eigen::Index i = lo; i <= hi; ++i) {
        if (judged[static_cast<size_t>(i)]) around.push_back(alone[i]);
      }
      threshold[static_cast<size_t>(k)] =
          std::max(out->threshold_deg, options.local_factor * Median(std::move(around)));
    }
    out->row_threshold_deg[k] = threshold[static_cast<size_t>(k)];
    if (out->deviation_deg[k] > threshold[static_cast<size_t>(k)]) {
      (*candidate)[static_cast<size_t>(k)] = 1;
    }
  }
  return threshold;
}

// Each cluster of consecutive candidates (a glitch and the neighbours it pulled along) is
// judged as runs: a run [a, b] of up to max_spike_rows rows in it is a spike when the
// quadratic through the nearest rows outside it (not spikes found so far) misses every
// row of it by the row's threshold and by rms_factor times the RMS of those neighbours
// about it. Where the run is the glitch, its neighbours are clean; a run that leaves a
// glitch row among the neighbours finds them scattered about the quadratic, and one that
// takes in a good row finds that row on it. The best-scoring run is taken, then the next
// in what is left of the cluster, until none passes. Returns the spike rows.
std::vector<char> PickSpikes(const SpikeFinder& finder, const RotationSpikeOptions& options,
                             const std::vector<double>& threshold,
                             const std::vector<char>& candidate) {
  std::vector<char> spike(candidate.size(), 0);
  auto score = [&](Eigen::Index a, Eigen::Index b) {
    const std::vector<Eigen::Index>& rows = finder.Neighbours(a, b, spike);
    if (rows.empty()) return 0.0;
    const Eigen::Index centre = rows.front();
    const QuadraticFit fit = finder.FitAround(centre, rows);
    const Eigen::Quaterniond c = finder.At(centre);
    double worst = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = a; i <= b; ++i) {
      if (!finder.Valid(i)) return 0.0;
      const Eigen::Quaterniond predicted =
          c * FromRotationVector(fit.At(static_cast<double>(i - centre)));
      const double miss = AngleDeg(predicted, finder.At(i));
      const double bar = std::max(threshold[static_cast<size_t>(i)], options.rms_factor * fit.rms);
      worst = std::min(worst, bar > 0.0 ? miss / bar : miss > 0.0 ? 2.0 : 0.0);
    }
    return worst;
  };
  ForEachRun(candidate, [&](Eigen::Index first, Eigen::Index last) {
    for (;;) {
      double best = 1.0;
      Eigen::Index best_a = -1, best_b = -1;
      for (Eigen::Index a = first; a <= last; ++a) {
        for (Eigen::Index b = a; b <= last && b - a < options.max_spike_rows; ++b) {
          bool free = true;
          for (Eigen::Index i = a; i <= b; ++i) free = free && !spike[static_cast<size_t>(i)];
          if (!free) break;
          const double sc = score(a, b);
          if (sc > best) {
            best = sc;
            best_a = a;
            best_b = b;
          }
        }
      }
      if (best_a < 0) break;
      for (Eigen::Index i = best_a; i <= best_b; ++i) spike[static_cast<size_t>(i)] = 1;
    }
  });
  return spike;
}

// Runs of spikes longer than max_spike_rows are motion; the others are replaced in `q` by
// the quadratic through their neighbours (rows listed in out->rows), and the rows after a
// run keep facing the repaired ones.
void ReplaceSpikes(const SpikeFinder& finder, const RotationSpikeOptions& options,
                   std::vector<char> candidate, Eigen::MatrixX4d* q, RotationSpikes* out) {
  const Eigen::Index n = q->rows();
  ForEachRun(candidate, [&](Eigen::Index first, Eigen::Index last) {
    const std::vector<Eigen::Index> rows = last - first + 1 <= options.max_spike_rows
                                               ? finder.Neighbours(first, last, candidate)
                                               : std::vector<Eigen::Index>();
    if (rows.empty()) {
      for (Eigen::Index i = first; i <= last; ++i) candidate[static_cast<size_t>(i)] = 0;
      return;
    }
    const Eigen::Index centre = rows.front();  // the nearest row before the run
    const QuadraticFit fit = finder.FitAround(centre, rows);
    const Eigen::Quaterniond c = finder.At(centre);
    for (Eigen::Index i = first; i <= last; ++i) {
      out->rows.push_back(i);
      Eigen::Vector4d r = ToWxyzVector(
          (c * FromRotationVector(fit.At(static_cast<double>(i - centre)))).normalized());
      if (r.dot(Eigen::Vector4d(q->row(i - 1).transpose())) < 0.0) r = -r;
      q->row(i) = r.transpose();
    }
    for (Eigen::Index i = last + 1; i < n && finder.Valid(i); ++i) {
      if (q->row(i).dot(q->row(i - 1)) >= 0.0) break;
      q->row(i) = -q->row(i);
    }
  });
}

}  // namespace

Result<RotationSpikes> FindRotationSpikes(const Eigen::MatrixX4d& quaternions_wxyz,
                                          const RotationSpikeOptions& options) {
  if (Status s = options.Validate(); !s.ok()) return s;
  RotationSpikes out;
  out.deviation_deg = Eigen::VectorXd::Zero(quaternions_wxyz.rows());
  Eigen::MatrixX4d& q = out.repaired_wxyz;
  q = quaternions_wxyz;
  if (Status s = MakeSignContinuous(&q); !s.ok()) return s;
  const double sigma =
      std::max(options.noise_sigma_deg.value_or(EstimateRotationNoise(quaternions_wxyz).sigma_deg),
               options.noise_floor_deg);
  out.noise_sigma_deg = sigma;
  out.threshold_deg = std::max(options.outlier_min_deg, options.outlier_sigmas * sigma);
  SpikeFinder finder(q, options);
  Eigen::VectorXd alone;
  std::vector<char> judged, candidate;
  MeasureDeviations(finder, options, &out, &alone, &judged);
  const std::vector<double> threshold = RowThresholds(options, alone, judged, &out, &candidate);
  ReplaceSpikes(finder, options, PickSpikes(finder, options, threshold, candidate), &q, &out);
  return out;
}

}  // namespace mocap
