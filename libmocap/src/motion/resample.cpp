#include "mocap/motion/resample.h"

#include <cmath>
#include <limits>

namespace mocap {

FrameTimes FrameTimesWithin(double start_s, double end_s, double rate_hz) {
  FrameTimes frames;
  frames.rate_hz = rate_hz;
  if (!(rate_hz > 0.0) || !(end_s >= start_s)) return frames;
  const double first = std::ceil(start_s * rate_hz - 1e-9 * rate_hz);
  const double last = std::floor(end_s * rate_hz + 1e-9 * rate_hz);
  frames.first_time_s = first / rate_hz;
  frames.count = last >= first ? static_cast<int64_t>(last - first) + 1 : 0;
  return frames;
}

Status ResampleOptions::Validate() const {
  if (!(time_tolerance_s >= 0) || !std::isfinite(time_tolerance_s))
    return Status(ErrorCode::kInvalidArgument,
                  "time_tolerance_s must be a finite number of seconds, >= 0");
  return Status::Ok();
}

Eigen::MatrixX3d Resample(const Motion& motion, const FrameTimes& frames,
                          const ResampleOptions& options) {
  Eigen::MatrixX3d out(frames.count, 3);
  const double t_min = motion.StartTime() - options.time_tolerance_s;
  const double t_max = motion.EndTime() + options.time_tolerance_s;
  Motion::Cursor cursor;
  for (int64_t i = 0; i < frames.count; ++i) {
    const double t = frames.Time(i);
    if (t < t_min || t > t_max) {
      out.row(i).setConstant(std::numeric_limits<double>::quiet_NaN());
    } else if (options.exact_inverse) {
      out.row(i) = motion.Position(t).transpose();
    } else {
      out.row(i) = motion.Position(t, &cursor).transpose();
    }
  }
  return out;
}

Eigen::MatrixX3d ResamplePieces(const std::vector<const Motion*>& pieces,
                                const FrameTimes& frames) {
  Eigen::MatrixX3d out =
      Eigen::MatrixX3d::Constant(frames.count, 3, std::numeric_limits<double>::quiet_NaN());
  for (const Motion* piece : pieces) {
    const Eigen::MatrixX3d p = Resample(*piece, frames);
    for (int64_t i = 0; i < frames.count; ++i) {
      if (p.row(i).allFinite()) out.row(i) = p.row(i);
    }
  }
  return out;
}

}  // namespace mocap
