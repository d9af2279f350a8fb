// Timing edits on several markers at once, kept in sync. A timing edit (one that changes S
// only) computed on a reference marker is a warp of time: the edited marker is where it
// was at time w(t), w(t) = S⁻¹(S̄(t)). Giving every other marker the same warp, sampled at
// the frames (the paper's section 7, first method), keeps a rigid body rigid: at every
// frame all markers show one instant of the original motion.
#pragma once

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
  static Result<TimeWarp> FromEdit(const MotionGraph& original, const MotionGraph& edited, TimeRange new_range);
  // Old time for new time t.
  double operator()(double t) const;
  // dw/dt: 1 before the range, S̄'(t) / S'(w(t)) inside it, 1 after it.
  double Derivative(double t) const;
  // New time for old time t outside the edited range (times in it are moved inside it).
  double Forward(double t) const;
  double shift_s() const { return shift_; }
  const TimeRange& range() const { return range_; }

 private:
  MotionGraph original_, edited_;
  TimeRange range_;
  double shift_ = 0.0;
};

// The motion with its time warped. Where the warp is a shift or nothing, S is kept (its
// later part moved by the shift); over the range, S̄ is a cubic Hermite through
// S(w(t_i)) with slopes S'(w(t_i)) w'(t_i) at the range ends and the frames of the grid at
// `rate_hz` between them (slopes lowered where needed so that S̄ never decreases), so it
// is exact at the frames and C1 at the range ends.
Result<Motion> WarpMotion(const Motion& motion, const TimeWarp& warp, double rate_hz);

// The motion later by dt (its graph's knots moved; the path shared).
Result<Motion> ShiftedInTime(const Motion& motion, double dt);

// Inverse of a non-decreasing graph: the time at which it reaches distance s, searched in
// [t0, t1] (the first such time where S is flat).
double InverseDistance(const MotionGraph& graph, double s, double t0, double t1);

}  // namespace mocap
