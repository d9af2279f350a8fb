// The motion graph S fitted with few keys: a monotone C1 cubic (MotionGraph::FromSamples)
// through a subset of the per-sample distances, knots added at the worst sample until
// every sample is within the graph's own tolerance. The input must already be
// non-decreasing (isotonic regression of the smoothed distances), so the result never runs
// backwards, and between its keys it is smoother than the samples it stays close to.
#pragma once

#include <vector>

#include "mocap/motion/motion_graph.h"
#include "mocap/status.h"

namespace mocap {

struct GraphFitReport {
  int keys = 0;              // knots of S
  double max_error_mm = 0.0;  // largest |S(t_i) - s_i|
  int passes = 0;            // knot insertion passes
};

// `times_s` strictly increasing, `distances_mm` non-decreasing, one per time, at least two.
// `initial_knots`: sample indices to start from (sorted; the first and last sample are
// always knots), for instance the samples at the joints of Q. `tolerance_mm` > 0.
Result<MotionGraph> FitGraph(const std::vector<double>& times_s, const std::vector<double>& distances_mm,
                             double tolerance_mm, const std::vector<int>& initial_knots,
                             GraphFitReport* report = nullptr);

}  // namespace mocap
