// The checks the plot options' Validate functions share (not installed). Each message names
// the field and the allowed range, as CsvReadOptions::Validate does:
// "GapMapOptions::row_height_px must be in [2, 16384], is 1".
#pragma once

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>

#include "mocap/motion/time_range.h"
#include "mocap/status.h"

namespace mocap::plot::internal {

// The longest side of a picture, and the longest length drawn on one (px). A 16384 x 16384
// BGR picture is 768 MiB; OpenCV's sub-pixel coordinates (16 x the pixel, in an int) stay far
// from overflow.
inline constexpr int kMaxPictureSidePx = 16384;

inline std::string NumberText(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.9g", value);
  return text;
}

inline Status Refused(const std::string& field, const std::string& allowed,
                      const std::string& value) {
  return {ErrorCode::kInvalidArgument, field + " must be " + allowed + ", is " + value};
}

// An integer in [lo, hi].
inline Status CheckInt(const std::string& field, int value, int lo, int hi) {
  if (value >= lo && value <= hi) return Status::Ok();
  return Refused(field, "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
                 std::to_string(value));
}

inline Status CheckFinite(const std::string& field, double value) {
  if (std::isfinite(value)) return Status::Ok();
  return Refused(field, "finite", NumberText(value));
}

inline Status CheckNonNegative(const std::string& field, double value) {
  if (std::isfinite(value) && value >= 0.0) return Status::Ok();
  return Refused(field, "finite and non-negative", NumberText(value));
}

// A finite positive value, at most `hi`; `empty` says what an empty optional means, for
// the message.
inline Status CheckPositive(const std::string& field, double value,
                            double hi = std::numeric_limits<double>::max(),
                            const std::string& empty = "") {
  if (std::isfinite(value) && value > 0.0 && value <= hi) return Status::Ok();
  const std::string allowed = hi < std::numeric_limits<double>::max()
                                  ? "in (0, " + NumberText(hi) + "]"
                                  : std::string("finite and positive");
  return Refused(field, empty.empty() ? allowed : allowed + " (or empty: " + empty + ")",
                 NumberText(value));
}

// A length drawn on the picture (px): in [0, kMaxPictureSidePx].
inline Status CheckLengthPx(const std::string& field, double value) {
  if (value >= 0.0 && value <= kMaxPictureSidePx) return Status::Ok();
  return Refused(field, "in [0, " + std::to_string(kMaxPictureSidePx) + "]", NumberText(value));
}

// A time range to draw, when there is one: finite ends, start_s <= end_s.
inline Status CheckRange(const std::string& field, const std::optional<TimeRange>& range) {
  if (!range || (std::isfinite(range->start_s) && std::isfinite(range->end_s) &&
                 range->start_s <= range->end_s)) {
    return Status::Ok();
  }
  return Refused(field, "finite with start_s <= end_s",
                 "[" + NumberText(range->start_s) + ", " + NumberText(range->end_s) + "]");
}

// An options struct's field that is an options struct itself: its error, prefixed with the
// field ("PathViewOptions::view: ViewOptions::width_px must be ...").
inline Status Within(const std::string& field, const Status& status) {
  if (status.ok()) return status;
  return {status.code(), field + ": " + status.message()};
}

// The first of the checks that failed, or OK.
inline Status FirstError(std::initializer_list<Status> checks) {
  for (const Status& s : checks) {
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

}  // namespace mocap::plot::internal
