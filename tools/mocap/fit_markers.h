// Every marker of a take fitted, once for every command and the Python module (mocap fit,
// mocap edit and plot --edits, Python's fit and render_path): one loop, so that the marker
// choice, the order and the error text cannot drift between them.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "mocap/fit/fit.h"
#include "mocap/take/take.h"

namespace mocap::tool {

struct FittedMarker {
  size_t track = 0;  // its index in take.tracks
  TrackFit fit;
};

// The marker tracks of `take` (points that are not markers are never fitted), or only those
// named in `only` when it is not empty, fitted with `options` in track order. The first fit
// that fails stops it: "FILE: marker 'NAME': <the fit's error>".
Result<std::vector<FittedMarker>> FitEveryMarker(const Take& take, const FitOptions& options,
                                                 const std::string& file,
                                                 const std::vector<std::string>& only = {});

}  // namespace mocap::tool
