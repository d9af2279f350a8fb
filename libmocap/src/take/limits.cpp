#include "mocap/take/limits.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mocap {

double TakeMemoryBudgetBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  const double physical =
      pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 8e9;
  return 0.5 * physical;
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
