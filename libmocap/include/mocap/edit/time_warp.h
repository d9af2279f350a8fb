// Timing edits on several markers at once, kept in sync. A timing edit (one that changes S
// only) computed on a reference marker is a warp of time: the edited marker is where it
// was at time w(t), w(t) = S⁻¹(S̄(t)). Giving every other marker the same warp, sampled at
// the frames (the paper's section 7, first method), keeps a rigid body rigid: at every
// frame all markers show one instant of the original motion.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mocap/edit/graph_edit.h"
#include "mocap/motion/motion.h"
#include "mocap/motion/resample.h"

namespace mocap {

// The warp of a timing edit over `range` (the edited range in the new timing: for a time
// scale, [start, start + factor width]): w(t) = t before the range, S⁻¹(S̄(t)) inside it,
// and t - dt after it, dt = (new end time - old end time). The reference must move
// (S strictly increasing) over the range.
class TimeWarp {
 public:
  static Result<TimeWarp> FromEdit(const MotionGraph& original, const MotionGraph& edited,
                                   TimeRange new_range);
  // The warp of a time scale by `factor` over `range` (old times) on the take's clock
  // itself, for when no marker's motion spans the range to take a warp from: the clock
  // (one second a second) time-scaled as TimeScale scales a motion, end corrections
  // included, so w' is 1 outside the range and continuous at its ends. Fails as TimeScale
  // does (naming the allowed factors) when the corrections would make the clock run
  // backwards; `options.clamp` applies the nearest allowed factor instead.
  static Result<TimeWarp> FromTimeScale(TimeRange range, double factor,
                                        const EditOptions& options = {});
  // Old time for new time t.
  double operator()(double t) const;
  // dw/dt: 1 before the range, S̄'(t) / S'(w(t)) inside it, 1 after it.
  double Derivative(double t) const;
  // The same, given old_t = w(t) (found once for both).
  double Derivative(double t, double old_t) const;
  // New time for old time t: t before the range, t + dt after it, and inside it the first
  // new time whose old time is t (S̄⁻¹(S(t))), so that w(Forward(t)) = t.
  double Forward(double t) const;
  double shift_s() const { return shift_; }
  const TimeRange& range() const { return range_; }
  // The edited range in old times: [start, end - dt].
  TimeRange old_range() const { return TimeRange{range_.start_s, range_.end_s - shift_}; }

 private:
  MotionGraph original_, edited_;
  TimeRange range_;
  double shift_ = 0.0;
};

// A warp's values at new times, each found once: the markers of one timing edit share the
// warp and the take's frames, so each frame's old time (a bisection on S) is looked for
// once, not once per marker. The numbers are those of warp(t) and warp.Derivative(t), to
// the bit. Not for use by two threads at once; the warp must outlive it.
class WarpMemo {
 public:
  explicit WarpMemo(const TimeWarp& warp) : warp_(&warp) {}
  const TimeWarp& warp() const { return *warp_; }
  // {w(t), w'(t)}.
  std::pair<double, double> At(double t);

 private:
  const TimeWarp* warp_;
  std::unordered_map<uint64_t, std::pair<double, double>> values_;  // by t's bits
};

// The motion with its time warped: at new time t it is where it was at w(t). Any motion
// may be given, whether its time span holds the warp's range, overlaps only a part of it,
// or lies wholly before or after it (then it is kept, or moved by the shift, exactly).
// Outside the range S is kept (its later part moved by the shift); over the part of the
// range the motion spans, from Forward of its start (or the range's start) to Forward of
// its end (or the range's end), S̄ is a cubic Hermite through S(w(t_i)) with slopes
// S'(w(t_i)) w'(t_i) at those ends and the frames of the grid at `rate_hz` between them
// (slopes lowered where needed so that S̄ never decreases), so it is exact at the frames,
// starts and ends at the warped times of the motion's own ends, and is C1 at the range
// ends. Fails (naming the motion's span) when the warp squeezes the part inside the range
// to less than a nanosecond.
// `memo`, when given, holds `warp`'s values at the frames for the next call.
Result<Motion> WarpMotion(const Motion& motion, const TimeWarp& warp, double rate_hz,
                          WarpMemo* memo = nullptr);

// The motion later by dt (its graph's knots moved; the path shared).
Result<Motion> ShiftedInTime(const Motion& motion, double dt);

// Inverse of a non-decreasing graph: the time at which it reaches distance s, searched in
// [t0, t1] (the first such time where S is flat).
double InverseDistance(const MotionGraph& graph, double s, double t0, double t1);

}  // namespace mocap
