#include "mocap/take/resample_linear.h"

#include <cmath>
#include <limits>

namespace mocap {

Track ResampleLinear(const Track& track, const Take& take, const FrameTimes& frames) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kOnSample = 1e-6;  // frames
  Track out;
  out.name = track.name;
  out.file_label = track.file_label;
  out.kind = track.kind;
  out.positions_mm.setConstant(frames.count, 3, kNaN);
  const bool residuals = track.residuals.size() == track.FrameCount();
  if (residuals) out.residuals.setConstant(frames.count, -1.0);
  const int64_t n = track.FrameCount();
  bool all_exact = true;
  for (int64_t j = 0; j < frames.count; ++j) {
    // The row position of this time in the input: row i is at (first_frame + i) / rate.
    const double position =
        frames.Time(j) * take.frame_rate_hz - static_cast<double>(take.first_frame);
    if (!std::isfinite(position)) continue;
    const double nearest = std::round(position);
    if (std::abs(position - nearest) <= kOnSample) {
      if (nearest < 0.0 || nearest >= static_cast<double>(n)) continue;
      const int64_t r = static_cast<int64_t>(nearest);
      if (!track.IsValid(r)) continue;
      out.positions_mm.row(j) = track.positions_mm.row(r);
      if (residuals) out.residuals[j] = track.residuals[r];
      continue;
    }
    const double below = std::floor(position);
    if (below < 0.0 || below + 1.0 >= static_cast<double>(n)) continue;
    const int64_t r = static_cast<int64_t>(below);
    if (!track.IsValid(r) || !track.IsValid(r + 1)) continue;
    const double w = position - below;
    out.positions_mm.row(j) =
        (1.0 - w) * track.positions_mm.row(r) + w * track.positions_mm.row(r + 1);
    if (residuals) out.residuals[j] = 0.0;
    all_exact = false;
  }
  out.quantum_mm = all_exact ? track.quantum_mm : 0.0;
  return out;
}

}  // namespace mocap
