// The paper's section 8 conversion of sampled motion, without any smoothing: Q is the C1
// cubic spline through every sample (Catmull–Rom tangents on the knots u = 0, 1, ..., sample
// i at u = i), and S(t_i) = A(i), the arc length up to each sample, joined by MotionGraph's
// monotone cubic. Every output passes exactly through the input samples, so it also copies
// their noise; it is the reference conversion and the resampler for clean data.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "mocap/curve/arc_length.h"
#include "mocap/motion/motion.h"
#include "mocap/motion/resample.h"
#include "mocap/take/take.h"

namespace mocap {

// `positions_mm`: #samples by 3, all finite, at least two; sample i at start_time_s + i / rate_hz.
Result<Motion> InterpolateMotion(const Eigen::MatrixX3d& positions_mm, double start_time_s,
                                 double rate_hz, const ArcLengthOptions& arc_length = {});

struct InterpolateTakeOptions {
  // Output frame rate (Hz); empty (the default) keeps the take's rate.
  std::optional<double> rate_hz;
  // Markers to keep, by name; empty keeps all.
  std::vector<std::string> markers;
  ArcLengthOptions arc_length;
  ResampleOptions resample;

  // Ok, or kInvalidArgument naming the first option out of its range: a given rate_hz from
  // kMinOutputRateHz to kMaxFrameRateHz, and the arc length's and resampling's own.
  Status Validate() const;
};

struct InterpolateTakeResult {
  // Frames on the output grid (k / rate) within the input's time span; gaps stay gaps
  // (each valid run is interpolated on its own, nothing is invented between runs).
  Take take;
  // Per output track: the number of valid runs interpolated, and the path segments in all.
  std::vector<int> runs;
  std::vector<int> segments;
};

Result<InterpolateTakeResult> InterpolateTake(const Take& take,
                                              const InterpolateTakeOptions& options = {});

}  // namespace mocap
