// A stretch of a take's clock: the range an edit blends over, the range a picture shades.
#pragma once

namespace mocap {

// [start_s, end_s] (s).
struct TimeRange {
  double start_s = 0.0;
  double end_s = 0.0;
  double Width() const { return end_s - start_s; }
};

}  // namespace mocap
