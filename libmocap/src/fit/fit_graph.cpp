#include "mocap/fit/fit_graph.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "fit/sample_ranges.h"

namespace mocap {
namespace {

// Intervals between knots per parallel task in FitGraph (a few thousand samples).
constexpr size_t kIntervalGrain = 256;

}  // namespace

Status GraphFitOptions::Validate() const {
  if (!(tolerance_mm > 0) || !std::isfinite(tolerance_mm))
    return Status(ErrorCode::kInvalidArgument, "the graph tolerance must be positive");
  return Status::Ok();
}

Result<GraphFit> FitGraph(const std::vector<double>& t, const std::vector<double>& s,
                          const std::vector<int>& initial_knots, const GraphFitOptions& options) {
  const int n = static_cast<int>(t.size());
  if (n < 2 || s.size() != t.size())
    return Status(ErrorCode::kInvalidArgument,
                  "a motion graph needs at least two samples and one distance per time");
  if (Status valid = options.Validate(); !valid.ok()) return valid;
  std::vector<int> knots = {0};
  for (int k : initial_knots) {
    if (k > knots.back() && k < n - 1) knots.push_back(k);
  }
  knots.push_back(n - 1);
  GraphFitReport local;
  std::vector<double> kt, ks;
  std::vector<double> worst;  // per interval between knots: the largest error, and where
  std::vector<int> worst_at;
  for (;;) {
    ++local.passes;
    kt.clear();
    ks.clear();
    for (int k : knots)
      kt.push_back(t[static_cast<size_t>(k)]), ks.push_back(s[static_cast<size_t>(k)]);
    Result<MotionGraph> graph = MotionGraph::FromSamples(kt, ks);
    if (!graph.ok()) return graph.status();
    // The worst sample of every interval that misses the tolerance becomes a knot. The
    // intervals are measured in parallel (each from its own samples), then taken in order.
    const size_t intervals = knots.size() - 1;
    worst.assign(intervals, 0.0);
    worst_at.assign(intervals, -1);
    oneapi::tbb::parallel_for(
        oneapi::tbb::blocked_range<size_t>(0, intervals, kIntervalGrain),
        [&](const oneapi::tbb::blocked_range<size_t>& range) {
          MotionGraph::Cursor cursor;
          for (size_t j = range.begin(); j != range.end(); ++j) {
            for (int i = knots[j] + 1; i < knots[j + 1]; ++i) {
              const double e = std::abs(graph->Distance(t[static_cast<size_t>(i)], &cursor) -
                                        s[static_cast<size_t>(i)]);
              if (e > worst[j]) worst[j] = e, worst_at[j] = i;
            }
          }
        });
    std::vector<int> next;
    next.reserve(knots.size());
    local.max_error_mm = 0.0;
    for (size_t j = 0; j < intervals; ++j) {
      next.push_back(knots[j]);
      local.max_error_mm = std::max(local.max_error_mm, worst[j]);
      if (worst[j] > options.tolerance_mm && worst_at[j] > 0) next.push_back(worst_at[j]);
    }
    next.push_back(knots.back());
    if (next.size() == knots.size()) {
      local.keys = static_cast<int>(knots.size());
      return GraphFit{std::move(graph).value(), local};
    }
    knots = std::move(next);
  }
}

namespace {

// Sorted, without repeats.
void Normalize(std::vector<int>* v) {
  std::sort(v->begin(), v->end());
  v->erase(std::unique(v->begin(), v->end()), v->end());
}

// FitGraphInSpaceTime's state: the samples, the distances S is fitted to (moved where a
// sample is pinned), the knots, and the graph fitted so far.
class SpaceTimeFitter {
 public:
  SpaceTimeFitter(const MotionPath& path, const Eigen::MatrixX3d& samples,
                  const std::vector<double>& t, std::vector<double> s,
                  const std::vector<double>& closest, std::vector<int> knots,
                  const SpaceTimeOptions& options)
      : path_(path),
        samples_(samples),
        t_(t),
        s_(std::move(s)),
        closest_(closest),
        knots_(std::move(knots)),
        options_(options),
        m_(t.size()),
        length_(path.Length()) {}

  Result<SpaceTimeFit> Run();

 private:
  Eigen::Vector3d Sample(size_t k) const {
    return samples_.row(static_cast<Eigen::Index>(k)).transpose();
  }
  Eigen::Vector3d PointAt(double distance, ArcLength::Cursor* cursor) const {
    return path_.Position(
        path_.arc_length().InverseFast(std::clamp(distance, 0.0, length_), cursor));
  }
  Status Refit();
  void ReferenceSpeeds();
  void FindMisses(std::vector<int>* missed);
  void FindFast(std::vector<int>* fast);
  double NearestWithin(size_t k, double from) const;
  void PinMisses(const std::vector<int>& missed, bool last);

  const MotionPath& path_;
  const Eigen::MatrixX3d& samples_;
  const std::vector<double>& t_;
  std::vector<double> s_;
  const std::vector<double>& closest_;
  std::vector<int> knots_;
  const SpaceTimeOptions& options_;
  const size_t m_;
  const double length_;
  std::vector<double> reference_;  // per interval: the rule's reference speed
  SpaceTimeFit fit_;
};

Status SpaceTimeFitter::Refit() {
  Result<GraphFit> fitted = FitGraph(t_, s_, knots_, options_.graph);
  if (!fitted.ok()) return fitted.status();
  fit_.graph = std::move(fitted->graph);
  fit_.report = fitted->report;
  return Status::Ok();
}

// Chord speeds of the sample intervals, and the rule's reference per interval.
void SpaceTimeFitter::ReferenceSpeeds() {
  reference_.assign(m_ > 0 ? m_ - 1 : 0, 0.0);
  if (!(options_.speed_ratio > 0) || m_ <= 1) return;
  std::vector<double> chord(m_ - 1);
  for (size_t i = 0; i + 1 < m_; ++i)
    chord[i] = (Sample(i + 1) - Sample(i)).norm() / (t_[i + 1] - t_[i]);
  for (size_t i = 0; i + 1 < m_; ++i) {
    const size_t a = i >= 2 ? i - 2 : 0, b = std::min(m_ - 2, i + 2);
    for (size_t j = a; j <= b; ++j) reference_[i] = std::max(reference_[i], chord[j]);
  }
}

// The samples P misses, and the largest miss. In parallel ranges, each with its own
// cursors (a cursor only speeds the search up; the point found does not depend on it),
// the misses joined in order.
void SpaceTimeFitter::FindMisses(std::vector<int>* missed) {
  internal::RangeFindings misses = internal::FindInSampleRanges(
      m_, [&](size_t first, size_t last, double* worst, std::vector<int>* found) {
        ArcLength::Cursor cursor;
        MotionGraph::Cursor graph_cursor;
        for (size_t k = first; k < last; ++k) {
          const double d =
              (PointAt(fit_.graph.Distance(t_[k], &graph_cursor), &cursor) - Sample(k)).norm();
          *worst = std::max(*worst, d);
          if (d > options_.tolerance_mm) found->push_back(static_cast<int>(k));
        }
      });
  fit_.space_time.max_error_mm = misses.largest;
  fit_.space_time.misses = static_cast<int64_t>(misses.flagged.size());
  if (missed != nullptr) *missed = std::move(misses.flagged);
}

// The intervals over which S runs too fast (their first sample), and the largest ratio;
// in parallel ranges as FindMisses.
void SpaceTimeFitter::FindFast(std::vector<int>* fast) {
  const size_t intervals = m_ > 0 ? m_ - 1 : 0;
  internal::RangeFindings found = internal::FindInSampleRanges(
      intervals, [&](size_t first, size_t last, double* worst, std::vector<int>* flagged) {
        MotionGraph::Cursor cursor;
        for (size_t i = first; i < last; ++i) {
          const double h = t_[i + 1] - t_[i];
          const double allowed =
              options_.speed_ratio * reference_[i] + options_.graph.tolerance_mm / h;
          double before = fit_.graph.Distance(t_[i], &cursor), fastest = 0.0;
          for (int q = 1; q <= 4; ++q) {
            const double now =
                fit_.graph.Distance(q == 4 ? t_[i + 1] : t_[i] + q * h / 4.0, &cursor);
            fastest = std::max(fastest, (now - before) * 4.0 / h);
            before = now;
          }
          *worst = std::max(*worst, fastest / allowed);
          if (fastest > allowed) flagged->push_back(static_cast<int>(i));
        }
      });
  fit_.space_time.max_speed_ratio = found.largest;
  if (fast != nullptr) *fast = std::move(found.flagged);
}

// The distance nearest S(t_k) on the way to the sample's closest point at which P is
// within the pin fraction of the tolerance (bisection; P's distance to the sample need
// not be monotone on the way, any crossing will do).
double SpaceTimeFitter::NearestWithin(size_t k, double from) const {
  const double target = options_.pin_fraction * options_.tolerance_mm;
  ArcLength::Cursor cursor;
  auto miss = [&](double distance) { return (PointAt(distance, &cursor) - Sample(k)).norm(); };
  double bad = from, good = closest_[k];
  if (!(miss(good) <= target)) return good;
  for (int iter = 0; iter < 40 && std::abs(good - bad) > 1e-6; ++iter) {
    const double mid = 0.5 * (bad + good);
    (miss(mid) <= target ? good : bad) = mid;
  }
  return good;
}

// The missed samples' distances pinned (at their closest points on the last pass), in
// order, and their neighbours moved out of the way so that s stays non-decreasing.
void SpaceTimeFitter::PinMisses(const std::vector<int>& missed, bool last) {
  std::vector<double> pinned(missed.size());
  MotionGraph::Cursor graph_cursor;
  for (size_t j = 0; j < missed.size(); ++j) {
    const size_t k = static_cast<size_t>(missed[j]);
    pinned[j] = last ? closest_[k] : NearestWithin(k, fit_.graph.Distance(t_[k], &graph_cursor));
  }
  double floor = 0.0;
  for (size_t j = 0; j < missed.size(); ++j) {
    const size_t k = static_cast<size_t>(missed[j]);
    s_[k] = std::clamp(std::max(pinned[j], floor), 0.0, length_);
    floor = s_[k];
    for (size_t i = k; i-- > 0 && s_[i] > s_[k];) s_[i] = s_[k];
    for (size_t i = k + 1; i < m_ && s_[i] < s_[k]; ++i) s_[i] = s_[k];
  }
}

Result<SpaceTimeFit> SpaceTimeFitter::Run() {
  if (Status s = Refit(); !s.ok()) return s;
  ReferenceSpeeds();
  SpaceTimeReport& st = fit_.space_time;
  for (int pass = 0;; ++pass) {
    std::vector<int> missed, fast;
    if (options_.position_guarantee) FindMisses(&missed);
    if (options_.speed_ratio > 0) FindFast(&fast);
    if ((missed.empty() && fast.empty()) || pass > options_.passes) break;
    // The last pass keys the misses left at their closest points.
    PinMisses(missed, pass == options_.passes);
    const size_t before = knots_.size();
    knots_.insert(knots_.end(), missed.begin(), missed.end());
    Normalize(&knots_);
    const size_t after_pins = knots_.size();
    for (int i : fast) {
      knots_.push_back(i);
      knots_.push_back(i + 1);
    }
    Normalize(&knots_);
    st.pinned_samples += static_cast<int>(after_pins - before);
    st.speed_keys += static_cast<int>(knots_.size() - after_pins);
    if (knots_.size() == before && missed.empty()) break;  // nothing new to key
    if (Status s = Refit(); !s.ok()) return s;
  }
  if (!options_.position_guarantee) FindMisses(nullptr);
  if (!(options_.speed_ratio > 0)) st.max_speed_ratio = 0.0;
  return std::move(fit_);
}

}  // namespace

Status SpaceTimeOptions::Validate() const {
  if (Status s = graph.Validate(); !s.ok()) return s;
  if (position_guarantee && !(tolerance_mm > 0 && std::isfinite(tolerance_mm)))
    return Status(ErrorCode::kInvalidArgument, "the position guarantee needs a positive tolerance");
  if (!(pin_fraction > 0 && pin_fraction <= 1))
    return Status(ErrorCode::kInvalidArgument, "pin_fraction must be in (0, 1]");
  if (passes < 0 || passes > 100)
    return Status(ErrorCode::kInvalidArgument, "passes must be from 0 to 100");
  if (!(speed_ratio >= 0) || !std::isfinite(speed_ratio))
    return Status(ErrorCode::kInvalidArgument,
                  "speed_ratio must be finite, >= 0 (0 turns the check off)");
  return Status::Ok();
}

Result<SpaceTimeFit> FitGraphInSpaceTime(const MotionPath& path, const Eigen::MatrixX3d& samples,
                                         const std::vector<double>& t, std::vector<double> s,
                                         const std::vector<double>& closest, std::vector<int> knots,
                                         const SpaceTimeOptions& options) {
  const size_t m = t.size();
  if (static_cast<size_t>(samples.rows()) != m || s.size() != m || closest.size() != m) {
    return Status(ErrorCode::kInvalidArgument,
                  "one sample, one distance and one closest-point distance per time are needed");
  }
  if (Status valid = options.Validate(); !valid.ok()) return valid;
  return SpaceTimeFitter(path, samples, t, std::move(s), closest, std::move(knots), options).Run();
}

}  // namespace mocap
