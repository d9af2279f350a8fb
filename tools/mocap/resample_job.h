// `mocap resample`'s work on a take in memory, shared by the command and the Python module
// (mocap.resample): every valid run of the markers interpolated as Q and S at the new rate
// (fit/interpolate.h), and the points that are not markers carried along, linear in time
// (take/resample_linear.h), in their places among them.
#pragma once

#include <vector>

#include "mocap/fit/interpolate.h"
#include "mocap/status.h"
#include "mocap/take/take.h"

namespace mocap::tool {

// The output take and, per output track, the runs and path segments of its interpolation
// (-1 for the points carried along).
struct Resampled {
  Take take;
  std::vector<int> runs, segments;
};

// The error is InterpolateTake's (the command prefixes the input's name).
Result<Resampled> ResampleTakeMarkers(const Take& in, const InterpolateTakeOptions& options);

}  // namespace mocap::tool
