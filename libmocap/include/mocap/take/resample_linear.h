// Resampling a track by straight lines between its samples: for the points that are not
// markers (joint angles, forces, moments, powers), which carry no motion path to follow and
// are moved to another frame grid as plain numbers.
#pragma once

#include "mocap/motion/resample.h"
#include "mocap/take/take.h"

namespace mocap {

// `track` of `take` (row i at take.Time(i)) at the times of `frames`. Each component is
// interpolated linearly in time between the two samples around a time; a time within 1e-6
// of a frame of a sample takes that sample exactly, with its residual. A time beside a gap,
// or outside the samples, is a gap. Interpolated samples get residual 0 (processed data),
// gaps -1, where the track has residuals. Name and kind are kept; quantum_mm too when every
// sample was taken exactly, else 0 (interpolated values are off the file's step).
Track ResampleLinear(const Track& track, const Take& take, const FrameTimes& frames);

}  // namespace mocap
