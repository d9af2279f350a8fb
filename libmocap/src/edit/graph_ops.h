// The graph edits without their checks and refusal search, for the path edits to combine:
// S with an edit applied, for a path of the given length (the path may have changed).
#pragma once

#include "mocap/edit/graph_edit.h"

namespace mocap::internal {

// S + delta F over the range (F positional, peak at t).
Result<MotionGraph> TranslatedGraph(const PiecewiseBezier1& s, double length, double t,
                                    double delta, TimeRange r, const EditOptions& o);

// The range scaled in time and in distance (around its start), later motion shifted by the
// changes, and the end correction that restores the continuity.
Result<MotionGraph> ScaledGraph(const PiecewiseBezier1& s, double length, TimeRange r,
                                double time_factor, double distance_factor, const EditOptions& o);

}  // namespace mocap::internal
