// Resampling a motion at frame times: the positions P(t_i) at t_i = first_time_s + i / rate_hz.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mocap/motion/motion.h"
#include "mocap/status.h"

namespace mocap {

struct FrameTimes {
  double first_time_s = 0.0;
  double rate_hz = 0.0;
  int64_t count = 0;
  double Time(int64_t i) const { return first_time_s + static_cast<double>(i) / rate_hz; }
};

// The frame times of a grid at rate_hz (frames at k / rate_hz, k integer) that fall within
// [start_s, end_s], allowing 1e-9 s of rounding at both ends.
FrameTimes FrameTimesWithin(double start_s, double end_s, double rate_hz);

struct ResampleOptions {
  // Use the exact (Newton) A⁻¹ instead of the certified table; slower, for checks.
  bool exact_inverse = false;
  // Frames more than this outside [StartTime, EndTime] of the motion are gaps (NaN rows):
  // resampling never invents motion beyond the data.
  double time_tolerance_s = 1e-9;

  // Ok, or kInvalidArgument when time_tolerance_s is not finite and >= 0.
  Status Validate() const;
};

// #frames by 3 positions in mm; NaN rows outside the motion's time range. `options` must
// be valid (ResampleOptions::Validate; InterpolateTake checks them).
Eigen::MatrixX3d Resample(const Motion& motion, const FrameTimes& frames,
                          const ResampleOptions& options = {});

// The pieces of one track (motions over separate time spans) at the frames: each frame
// from the piece that covers it (the later one where two meet), NaN where none does.
Eigen::MatrixX3d ResamplePieces(const std::vector<const Motion*>& pieces, const FrameTimes& frames);

}  // namespace mocap
