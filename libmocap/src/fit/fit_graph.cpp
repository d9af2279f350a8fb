#include "mocap/fit/fit_graph.h"

#include <algorithm>
#include <cmath>

namespace mocap {

Result<MotionGraph> FitGraph(const std::vector<double>& t, const std::vector<double>& s,
                             double tolerance_mm, const std::vector<int>& initial_knots,
                             GraphFitReport* report) {
  const int n = static_cast<int>(t.size());
  if (n < 2 || s.size() != t.size())
    return Status(ErrorCode::kInvalidArgument,
                  "a motion graph needs at least two samples and one distance per time");
  if (!(tolerance_mm > 0))
    return Status(ErrorCode::kInvalidArgument, "the graph tolerance must be positive");
  std::vector<int> knots = {0};
  for (int k : initial_knots) {
    if (k > knots.back() && k < n - 1) knots.push_back(k);
  }
  knots.push_back(n - 1);
  GraphFitReport local;
  std::vector<double> kt, ks;
  for (;;) {
    ++local.passes;
    kt.clear();
    ks.clear();
    for (int k : knots)
      kt.push_back(t[static_cast<size_t>(k)]), ks.push_back(s[static_cast<size_t>(k)]);
    Result<MotionGraph> graph = MotionGraph::FromSamples(kt, ks);
    if (!graph.ok()) return graph.status();
    // The worst sample of every interval that misses the tolerance becomes a knot.
    std::vector<int> next;
    next.reserve(knots.size());
    local.max_error_mm = 0.0;
    MotionGraph::Cursor cursor;
    for (size_t j = 0; j + 1 < knots.size(); ++j) {
      next.push_back(knots[j]);
      double worst = 0.0;
      int at = -1;
      for (int i = knots[j] + 1; i < knots[j + 1]; ++i) {
        const double e = std::abs(graph->Distance(t[static_cast<size_t>(i)], &cursor) -
                                  s[static_cast<size_t>(i)]);
        if (e > worst) worst = e, at = i;
      }
      local.max_error_mm = std::max(local.max_error_mm, worst);
      if (worst > tolerance_mm && at > 0) next.push_back(at);
    }
    next.push_back(knots.back());
    if (next.size() == knots.size()) {
      local.keys = static_cast<int>(knots.size());
      if (report != nullptr) *report = local;
      return graph;
    }
    knots = std::move(next);
  }
}

}  // namespace mocap

namespace mocap {
namespace {

// Sorted, without repeats.
void Normalize(std::vector<int>* v) {
  std::sort(v->begin(), v->end());
  v->erase(std::unique(v->begin(), v->end()), v->end());
}

}  // namespace

Result<MotionGraph> FitGraphInSpaceTime(const MotionPath& path, const Eigen::MatrixX3d& samples,
                                        const std::vector<double>& t, std::vector<double> s,
                                        const std::vector<double>& closest,
                                        double graph_tolerance_mm, std::vector<int> knots,
                                        const SpaceTimeRules& rules, GraphFitReport* report,
                                        SpaceTimeReport* space_time) {
  const size_t m = t.size();
  if (static_cast<size_t>(samples.rows()) != m || s.size() != m || closest.size() != m) {
    return Status(ErrorCode::kInvalidArgument,
                  "one sample, one distance and one closest-point distance per time are needed");
  }
  if (rules.position_guarantee && !(rules.tolerance_mm > 0)) {
    return Status(ErrorCode::kInvalidArgument, "the position guarantee needs a positive tolerance");
  }
  const double length = path.Length();
  GraphFitReport local;
  SpaceTimeReport st;
  Result<MotionGraph> fitted = FitGraph(t, s, graph_tolerance_mm, knots, &local);
  if (!fitted.ok()) return fitted;

  auto sample = [&](size_t k) -> Eigen::Vector3d {
    return samples.row(static_cast<Eigen::Index>(k)).transpose();
  };
  auto point_at = [&](double distance, ArcLength::Cursor* cursor) {
    return path.Position(path.arc_length().InverseFast(std::clamp(distance, 0.0, length), cursor));
  };
  // Chord speeds of the sample intervals, and the rule's reference per interval.
  std::vector<double> reference(m > 0 ? m - 1 : 0, 0.0);
  if (rules.speed_ratio > 0 && m > 1) {
    std::vector<double> chord(m - 1);
    for (size_t i = 0; i + 1 < m; ++i)
      chord[i] = (sample(i + 1) - sample(i)).norm() / (t[i + 1] - t[i]);
    for (size_t i = 0; i + 1 < m; ++i) {
      const size_t a = i >= 2 ? i - 2 : 0, b = std::min(m - 2, i + 2);
      for (size_t j = a; j <= b; ++j) reference[i] = std::max(reference[i], chord[j]);
    }
  }
  // The samples P misses, and the largest miss.
  auto find_misses = [&](const MotionGraph& g, std::vector<int>* missed) {
    double worst = 0.0;
    int64_t count = 0;
    ArcLength::Cursor cursor;
    MotionGraph::Cursor graph_cursor;
    for (size_t k = 0; k < m; ++k) {
      const double d = (point_at(g.Distance(t[k], &graph_cursor), &cursor) - sample(k)).norm();
      worst = std::max(worst, d);
      if (d > rules.tolerance_mm) {
        ++count;
        if (missed != nullptr) missed->push_back(static_cast<int>(k));
      }
    }
    st.max_error_mm = worst;
    st.misses = count;
  };
  // The intervals over which S runs too fast (their first sample), and the largest ratio.
  auto find_fast = [&](const MotionGraph& g, std::vector<int>* fast) {
    double worst = 0.0;
    MotionGraph::Cursor cursor;
    for (size_t i = 0; i + 1 < m; ++i) {
      const double h = t[i + 1] - t[i];
      const double allowed = rules.speed_ratio * reference[i] + graph_tolerance_mm / h;
      double before = g.Distance(t[i], &cursor), fastest = 0.0;
      for (int q = 1; q <= 4; ++q) {
        const double now = g.Distance(q == 4 ? t[i + 1] : t[i] + q * h / 4.0, &cursor);
        fastest = std::max(fastest, (now - before) * 4.0 / h);
        before = now;
      }
      worst = std::max(worst, fastest / allowed);
      if (fastest > allowed && fast != nullptr) fast->push_back(static_cast<int>(i));
    }
    st.max_speed_ratio = worst;
  };
  // The distance nearest S(t_k) on the way to the sample's closest point at which P is
  // within the pin fraction of the tolerance (bisection; P's distance to the sample need
  // not be monotone on the way, any crossing will do).
  auto nearest_within = [&](size_t k, double from) {
    const double target = rules.pin_fraction * rules.tolerance_mm;
    ArcLength::Cursor cursor;
    auto miss = [&](double distance) { return (point_at(distance, &cursor) - sample(k)).norm(); };
    double bad = from, good = closest[k];
    if (!(miss(good) <= target)) return good;
    for (int iter = 0; iter < 40 && std::abs(good - bad) > 1e-6; ++iter) {
      const double mid = 0.5 * (bad + good);
      (miss(mid) <= target ? good : bad) = mid;
    }
    return good;
  };

  for (int pass = 0;; ++pass) {
    std::vector<int> missed, fast;
    if (rules.position_guarantee) find_misses(*fitted, &missed);
    if (rules.speed_ratio > 0) find_fast(*fitted, &fast);
    if ((missed.empty() && fast.empty()) || pass > rules.passes) break;
    // The last pass keys the misses left at their closest points.
    const bool last = pass == rules.passes;
    std::vector<double> pinned(missed.size());
    MotionGraph::Cursor graph_cursor;
    for (size_t j = 0; j < missed.size(); ++j) {
      const size_t k = static_cast<size_t>(missed[j]);
      pinned[j] = last ? closest[k] : nearest_within(k, fitted->Distance(t[k], &graph_cursor));
    }
    // The pinned distances in order, and their neighbours moved out of the way.
    double floor = 0.0;
    for (size_t j = 0; j < missed.size(); ++j) {
      const size_t k = static_cast<size_t>(missed[j]);
      s[k] = std::clamp(std::max(pinned[j], floor), 0.0, length);
      floor = s[k];
      for (size_t i = k; i-- > 0 && s[i] > s[k];) s[i] = s[k];
      for (size_t i = k + 1; i < m && s[i] < s[k]; ++i) s[i] = s[k];
    }
    const size_t before = knots.size();
    knots.insert(knots.end(), missed.begin(), missed.end());
    Normalize(&knots);
    const size_t after_pins = knots.size();
    for (int i : fast) {
      knots.push_back(i);
      knots.push_back(i + 1);
    }
    Normalize(&knots);
    st.pinned_samples += static_cast<int>(after_pins - before);
    st.speed_keys += static_cast<int>(knots.size() - after_pins);
    if (knots.size() == before && missed.empty()) break;  // nothing new to key
    fitted = FitGraph(t, s, graph_tolerance_mm, knots, &local);
    if (!fitted.ok()) return fitted;
  }
  if (!rules.position_guarantee) find_misses(*fitted, nullptr);
  if (!(rules.speed_ratio > 0)) st.max_speed_ratio = 0.0;
  if (report != nullptr) *report = local;
  if (space_time != nullptr) *space_time = st;
  return fitted;
}

}  // namespace mocap
