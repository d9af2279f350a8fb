// Spikes in a captured track: rows whose sample stands off the quadratic through its valid
// neighbours by more than a threshold, more than the samples around it stand off theirs,
// and more than the quadratic misses its neighbours (FindSpikes in fit.h calls it).
#pragma once

#include <cstdint>
#include <vector>

#include "mocap/take/take.h"

namespace mocap::internal {

// The rows of `track` that are spikes, sorted. `threshold_mm`: the deviation a spike must
// exceed; `sigma_mm`: the noise per axis, which floors the surroundings' statistics;
// `moved_mm`: how far a cleanup already moved each sample (0 on a capture; see
// Track::capture_sigma_mm); `half_window`: rows each side of the local quadratics (>= 2);
// `max_run`: runs of more rows than this are motion and kept (0: any run is a spike).
std::vector<int64_t> FindOutliers(const Track& track, double threshold_mm, double sigma_mm,
                                  double moved_mm, int half_window, int max_run);

}  // namespace mocap::internal
