#include "mocap/take/limits.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "internal/number_text.h"

namespace mocap {

double TakeMemoryBudgetBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  const double physical =
      pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 8e9;
  return 0.5 * physical;
}

namespace {

// A bound in plain digits ("0.001", "1000000"): %g with enough digits for the bounds here.
std::string Plain(double v) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

}  // namespace

std::string FrameRateRangeText() {
  return Plain(kMinFrameRateHz) + " to " + Plain(kMaxFrameRateHz) + " Hz";
}

Status CheckFrameRate(double rate_hz, const std::string& what) {
  if (rate_hz >= kMinFrameRateHz && rate_hz <= kMaxFrameRateHz) return Status::Ok();
  return Status(ErrorCode::kInvalidArgument, what + " " + internal::NumberText(rate_hz) +
                                                 " Hz is outside the accepted " +
                                                 FrameRateRangeText());
}

Status CheckFirstFrame(int64_t first_frame, const std::string& what) {
  if (first_frame >= -kMaxFirstFrame && first_frame <= kMaxFirstFrame) return Status::Ok();
  return Status(ErrorCode::kInvalidArgument,
                what + " " + std::to_string(first_frame) + " is beyond the accepted -" +
                    std::to_string(kMaxFirstFrame) + " to " + std::to_string(kMaxFirstFrame));
}

Status CheckTakeSize(double frames, double tracks, const std::string& what) {
  // Positions (3 doubles) and a residual per sample.
  const double bytes = frames * std::max(tracks, 1.0) * 4.0 * sizeof(double);
  const double budget = TakeMemoryBudgetBytes();
  if (std::isfinite(frames) && frames >= 0 && bytes <= budget) return Status::Ok();
  char text[256];
  std::snprintf(text, sizeof(text),
                "%s: %.6g frames of %.6g markers would need %.3g GB, more than the %.3g GB a take "
                "may use here",
                what.c_str(), frames, tracks, bytes / 1e9, budget / 1e9);
  return Status(ErrorCode::kInvalidArgument, text);
}

}  // namespace mocap
