// The limits the readers hold every file to, so that no count or rate read from a file can
// size an allocation beyond what the file holds, and numbers printed readably in their
// messages (not installed).
#pragma once

#include <cmath>
#include <string>

#include "internal/number_text.h"
#include "mocap/take/limits.h"

namespace mocap::internal {

// A frame rate must be in [kMinFrameRateHz, kMaxFrameRateHz] (mocap/take/limits.h), the
// range every writer and Take::Validate hold too, so that what is read can be written and
// what is written reads back: anything beyond a MHz is a corrupt field (a BVH 'Frame Time:
// 1e-12' would otherwise become a 1e12 Hz take), and a frame every 1000 s is the slowest.

inline bool IsSaneFrameRate(double rate_hz) {
  return rate_hz >= kMinFrameRateHz && rate_hz <= kMaxFrameRateHz;
}

// A number for a message in its shortest exact form, %g style where that is shorter:
// 1e+09, 0.0083333, 50, nan; never 309 digits.
inline std::string Readable(double value) {
  std::string out;
  AppendShortest(&out, value);
  return out;
}

// "0.001 to 1000000 Hz", for messages.
inline std::string SaneFrameRateRange() { return FrameRateRangeText(); }

}  // namespace mocap::internal
