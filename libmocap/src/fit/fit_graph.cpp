#include "mocap/fit/fit_graph.h"

#include <algorithm>
#include <cmath>

namespace mocap {

Result<MotionGraph> FitGraph(const std::vector<double>& t, const std::vector<double>& s, double tolerance_mm,
                             const std::vector<int>& initial_knots, GraphFitReport* report) {
  const int n = static_cast<int>(t.size());
  if (n < 2 || s.size() != t.size()) return Status(ErrorCode::kInvalidArgument, "a motion graph needs at least two samples and one distance per time");
  if (!(tolerance_mm > 0)) return Status(ErrorCode::kInvalidArgument, "the graph tolerance must be positive");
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
    for (int k : knots) kt.push_back(t[static_cast<size_t>(k)]), ks.push_back(s[static_cast<size_t>(k)]);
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
        const double e = std::abs(graph->Distance(t[static_cast<size_t>(i)], &cursor) - s[static_cast<size_t>(i)]);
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
