// The clock of an edit list: the output time -> input time map that its timing edits compose.
// Each timing edit warps the take's clock (time_warp.h: at new time t the take shows old time
// w(t)); after edits 1 .. n the output at time t shows the input at w1(w2(... wn(t))). Formats
// with one clock for every channel (BVH rotations) are retimed by it.
#pragma once

#include <vector>

#include "mocap/edit/time_warp.h"

namespace mocap {

class ClockMap {
 public:
  // One more timing edit, applied after the ones appended so far (ApplyEdit's `clock`).
  void Append(TimeWarp warp) { warps_.push_back(std::move(warp)); }
  // The input time the output shows at time `t_s`; t_s itself when no edit changed timing.
  double operator()(double t_s) const {
    for (auto w = warps_.rbegin(); w != warps_.rend(); ++w) t_s = (*w)(t_s);
    return t_s;
  }
  // The time on the clock of the edits before the warp numbered `first` (Append's order)
  // that the output shows at `t_s`: only the warps from `first` on are undone. Through(t, 0)
  // is the input time; Through(t, size()) is t. An edit of the list made after `first`
  // timing edits refers its times to that clock.
  double Through(double t_s, size_t first) const {
    for (size_t i = warps_.size(); i > first; --i) t_s = warps_[i - 1](t_s);
    return t_s;
  }
  bool IsIdentity() const { return warps_.empty(); }
  size_t size() const { return warps_.size(); }
  // The warp appended as number `i` (Append's order, from 0).
  const TimeWarp& warp(size_t i) const { return warps_[i]; }

 private:
  std::vector<TimeWarp> warps_;
};

}  // namespace mocap
