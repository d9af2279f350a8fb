#include "fit/outliers.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "fit/local_quadratic.h"

namespace mocap::internal {
namespace {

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

// FindOutliers' steps over one track: each valid row's deviation from its neighbours'
// quadratic, the candidates that stand out from their surroundings, and the judgement of
// each candidate against the quadratic through its neighbours without the other spikes.
class SpikeFinder {
 public:
  SpikeFinder(const Track& track, double threshold_mm, double sigma_mm, double moved_mm,
              int half_window)
      : track_(track),
        n_(track.FrameCount()),
        threshold_mm_(threshold_mm),
        sigma_mm_(sigma_mm),
        moved_mm_(moved_mm),
        half_window_(half_window),
        weights_(QuadraticCenterWeights(half_window, true)) {}

  void Deviations();
  std::vector<int64_t> Candidates() const;
  std::vector<int64_t> Confirmed(const std::vector<int64_t>& candidates);

 private:
  std::optional<double> Deviation(int64_t i);
  double Context(double observed, double noise) const;
  bool Judge(int64_t i, const std::function<bool(int64_t)>& left_out);
  bool StandsOut(int64_t p, int64_t q) const;  // p before q: larger deviation, then earlier

  const Track& track_;
  const int64_t n_;
  const double threshold_mm_, sigma_mm_, moved_mm_;
  const int half_window_;
  const std::vector<double> weights_;  // the quadratic's centre weights, centre left out
  double margin_ = 0.0;
  std::vector<double> dev_;  // per row; NaN where none
  std::vector<double> x_;    // scratch: neighbours' rows and positions
  std::vector<Eigen::Vector3d> y_;
};

// Distance of row i from the quadratic through its valid neighbours within half_window;
// nothing when fewer than four remain, or fewer than two on a side.
std::optional<double> SpikeFinder::Deviation(int64_t i) {
  const int64_t w = half_window_;
  if (i >= w && i + w < n_) {
    // A full window: the fit is a fixed weighted sum, if every neighbour is valid.
    Eigen::Vector3d fitted = Eigen::Vector3d::Zero();
    bool full = true;
    for (int64_t k = -w; k <= w && full; ++k) {
      if (k == 0) continue;
      const auto row = track_.positions_mm.row(i + k);
      full = row.allFinite();
      fitted += weights_[static_cast<size_t>(k + w)] * row.transpose();
    }
    if (full) return (fitted - track_.positions_mm.row(i).transpose()).norm();
  }
  x_.clear();
  y_.clear();
  int before = 0, after = 0;
  for (int64_t k = std::max<int64_t>(0, i - w); k <= std::min(n_ - 1, i + w); ++k) {
    if (k == i || !track_.IsValid(k)) continue;
    (k < i ? before : after) += 1;
    x_.push_back(static_cast<double>(k));
    y_.push_back(track_.positions_mm.row(k).transpose());
  }
  // Only between neighbours: next to a gap or a take's end the quadratic would be
  // extrapolated, and in fast motion that misses a good sample by far more than a spike
  // (a foot next to a gap was taken for a spike and moved by a metre).
  if (x_.size() < 4 || before < 2 || after < 2) return std::nullopt;
  return (QuadraticAt(x_, y_, static_cast<double>(i)) - track_.positions_mm.row(i).transpose())
      .norm();
}

void SpikeFinder::Deviations() {
  dev_.assign(static_cast<size_t>(n_), kNaN);
  for (int64_t i = 0; i < n_; ++i) {
    if (!track_.IsValid(i)) continue;
    const std::optional<double> d = Deviation(i);
    if (d) dev_[static_cast<size_t>(i)] = *d;
  }
  // Samples a cleanup has already moved, each by at most moved_mm, can stand off their
  // neighbours' fit by (1 + sum |w_k|) moved_mm more than they did: a spike must stand out
  // by that much more (0 on a capture).
  double sum_abs_w = 0.0;
  for (double w : weights_) sum_abs_w += std::abs(w);
  margin_ = (1.0 + sum_abs_w) * moved_mm_;
}

// The statistics of the surroundings: on a capture the noise is in them, and sigma only
// floors them; on a cleanup's output the fit took the noise out, and it is put back (in
// quadrature) so that they are what they were on the capture.
double SpikeFinder::Context(double observed, double noise) const {
  return moved_mm_ > 0 ? std::hypot(observed, noise) : std::max(observed, noise);
}

// The threshold also follows the motion: a sample is a candidate only when it deviates
// from its neighbours' fit many times more than the samples around it do from theirs.
// Fast stretches (a foot strike, a swing) miss a local quadratic by more than a fixed
// threshold at every sample, and a fixed threshold flags them all; a spike stands out
// from its own surroundings.
std::vector<int64_t> SpikeFinder::Candidates() const {
  // The surroundings' median deviation is at least what noise of sigma alone gives: the
  // deviation x_i - sum w_k x_(i+k) has sigma sqrt(1 + sum w_k^2) per axis, and the norm of
  // a 3D Gaussian has its median at 1.538 sigma. On a fit's output (smooth, but carrying
  // the capture's sigma, Track::capture_sigma_mm) the context is then the capture's, and a
  // second cleanup judges a sample as the first did.
  double sum_w2 = 0.0;
  for (double w : weights_) sum_w2 += w * w;
  const double noise_median = 1.538 * std::sqrt(1.0 + sum_w2) * sigma_mm_;
  const int64_t around = std::max<int64_t>(kOutlierContextRows, 5 * half_window_);
  std::vector<double> window;
  std::vector<int64_t> candidates;
  for (int64_t i = 0; i < n_; ++i) {
    const double d = dev_[static_cast<size_t>(i)] - margin_;
    if (!(d > threshold_mm_)) continue;
    window.clear();
    for (int64_t k = std::max<int64_t>(0, i - around); k <= std::min(n_ - 1, i + around); ++k) {
      const double v = dev_[static_cast<size_t>(k)];
      if (k != i && std::isfinite(v)) window.push_back(v);
    }
    if (!window.empty()) {
      auto mid = window.begin() + static_cast<long>(window.size() / 2);
      std::nth_element(window.begin(), mid, window.end());
      if (!(d > kOutlierContextFactor * Context(*mid, noise_median))) continue;
    }
    candidates.push_back(i);
  }
  return candidates;
}

// A spike also pulls its neighbours' fits, and stands out from how well the quadratic
// explains its neighbours. Each candidate is judged again against the quadratic through
// its nearest half_window valid neighbours on each side (within three half windows) that
// are not left out: it must still miss it by the threshold, and by kSpikeMisfitFactor
// times the neighbours' own RMS distance from it. At the onset of a fast move at a low
// rate the quadratic explains the neighbours badly too: the quadratic is the wrong model
// there, not the sample a spike. A candidate with too few neighbours cannot be judged and
// is kept.
bool SpikeFinder::Judge(int64_t i, const std::function<bool(int64_t)>& left_out) {
  const int64_t reach = 3 * static_cast<int64_t>(half_window_);
  x_.clear();
  y_.clear();
  for (int side : {-1, 1}) {
    int found = 0;
    for (int64_t k = i + side; k >= 0 && k < n_ && std::abs(k - i) <= reach && found < half_window_;
         k += side) {
      if (!track_.IsValid(k) || left_out(k)) continue;
      x_.push_back(static_cast<double>(k));
      y_.push_back(track_.positions_mm.row(k).transpose());
      ++found;
    }
    if (found < 2) return false;
  }
  const Eigen::Matrix3d q = QuadraticAbout(x_, y_, static_cast<double>(i));
  const double d = (q.row(0).transpose() - track_.positions_mm.row(i).transpose()).norm();
  double sum2 = 0.0;
  for (size_t j = 0; j < x_.size(); ++j) {
    const double u = x_[j] - static_cast<double>(i);
    sum2 += ((q.row(0) + u * q.row(1) + u * u * q.row(2)).transpose() - y_[j]).squaredNorm();
  }
  // Noise of sigma alone leaves the m neighbours of a quadratic (3 parameters per axis)
  // at sqrt(3 (m - 3) / m) sigma RMS.
  const double m = static_cast<double>(x_.size());
  const double misfit = Context(std::sqrt(sum2 / m), sigma_mm_ * std::sqrt(3.0 * (m - 3.0) / m));
  // On a cleanup's output each neighbour may have moved by moved_mm toward its fit, so
  // the capture's neighbours missed theirs by up to that much more: the same margin.
  return d - margin_ > threshold_mm_ && d - margin_ > kSpikeMisfitFactor * (misfit + moved_mm_);
}

bool SpikeFinder::StandsOut(int64_t p, int64_t q) const {
  const double dp = dev_[static_cast<size_t>(p)], dq = dev_[static_cast<size_t>(q)];
  return dp > dq || (dp == dq && p < q);
}

std::vector<int64_t> SpikeFinder::Confirmed(const std::vector<int64_t>& candidates) {
  std::vector<char> is_spike(static_cast<size_t>(n_), 0);
  std::vector<char> is_candidate(static_cast<size_t>(n_), 0);
  for (int64_t i : candidates) is_candidate[static_cast<size_t>(i)] = 1;
  std::vector<int64_t> order = candidates;
  std::sort(order.begin(), order.end(), [&](int64_t p, int64_t q) { return StandsOut(p, q); });
  // First the candidates from the largest down, each without the spikes found so far and
  // the candidates that stand out more than it: a sample next to a spike, a candidate only
  // because the spike pulled its fit, is then judged with its other neighbours and falls
  // below the threshold.
  for (int64_t i : order) {
    if (Judge(i, [&](int64_t k) {
          return is_spike[static_cast<size_t>(k)] ||
                 (is_candidate[static_cast<size_t>(k)] && StandsOut(k, i));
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
        Judge(i, [&](int64_t k) { return is_candidate[static_cast<size_t>(k)] != 0; })) {
      is_spike[static_cast<size_t>(i)] = 1;
    }
  }
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const int64_t i = *it;
    if (is_spike[static_cast<size_t>(i)] &&
        !Judge(i, [&](int64_t k) { return is_spike[static_cast<size_t>(k)] != 0; })) {
      is_spike[static_cast<size_t>(i)] = 0;
    }
  }
  std::vector<int64_t> confirmed;
  for (int64_t i : candidates) {
    if (is_spike[static_cast<size_t>(i)]) confirmed.push_back(i);
  }
  return confirmed;
}

}  // namespace

std::vector<int64_t> FindOutliers(const Track& track, double threshold_mm, double sigma_mm,
                                  double moved_mm, int half_window, int max_run) {
  SpikeFinder finder(track, threshold_mm, sigma_mm, moved_mm, half_window);
  finder.Deviations();
  std::vector<int64_t> confirmed = finder.Confirmed(finder.Candidates());
  // Runs longer than max_run rows are motion, not spikes (see FitOptions::max_spike_rows):
  // a seven-row move with one row that happened to fit is one run, not two of three.
  DropLongRuns(max_run, &confirmed);
  return confirmed;
}

}  // namespace mocap::internal
