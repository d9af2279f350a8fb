#include "mocap/edit/time_warp.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace mocap {

double InverseDistance(const MotionGraph& g, double s, double t0, double t1) {
  // Bisection on the monotone S: 60 halvings take any range to rounding.
  double lo = t0, hi = t1;
  if (g.Distance(lo) >= s) return lo;
  if (g.Distance(hi) <= s) return hi;
  for (int i = 0; i < 80 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (g.Distance(mid) < s ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Result<TimeWarp> TimeWarp::FromEdit(const MotionGraph& original, const MotionGraph& edited, TimeRange new_range) {
  TimeWarp w;
  w.original_ = original;
  w.edited_ = edited;
  w.range_ = new_range;
  w.shift_ = edited.EndTime() - original.EndTime();
  // The reference must move over the range, or the warp is not defined there.
  const double old_end = new_range.end_s - w.shift_;
  const int samples = 64;
  double last = original.Distance(new_range.start_s);
  for (int i = 1; i <= samples; ++i) {
    const double s = original.Distance(new_range.start_s + (old_end - new_range.start_s) * i / samples);
    if (!(s > last)) {
      return Status(ErrorCode::kInvalidArgument,
                    "timing edits on several markers follow the first marker's timing, which stands still in range_s; "
                    "name a marker that moves there first");
    }
    last = s;
  }
  return w;
}

double TimeWarp::operator()(double t) const {
  if (t <= range_.start_s) return t;
  if (t >= range_.end_s) return t - shift_;
  return InverseDistance(original_, edited_.Distance(t), range_.start_s, range_.end_s - shift_);
}

double TimeWarp::Forward(double t) const { return t <= range_.start_s ? t : t + shift_; }

Result<Motion> WarpMotion(const Motion& m, const TimeWarp& warp, double rate_hz) {
  const FrameTimes frames = FrameTimesWithin(warp.Forward(m.StartTime()), warp.Forward(m.EndTime()), rate_hz);
  if (frames.count < 2) return Status(ErrorCode::kInvalidArgument, "a warped motion needs at least two frames");
  std::vector<double> t(static_cast<size_t>(frames.count)), s(static_cast<size_t>(frames.count));
  for (int64_t i = 0; i < frames.count; ++i) {
    t[static_cast<size_t>(i)] = frames.Time(i);
    s[static_cast<size_t>(i)] = m.graph().Distance(warp(frames.Time(i)));
  }
  // The warp is monotone, so s is too, up to rounding of the inverse.
  for (size_t i = 1; i < s.size(); ++i) s[i] = std::max(s[i], s[i - 1]);
  Result<MotionGraph> g = MotionGraph::FromSamples(t, s);
  if (!g.ok()) return g.status();
  return Motion::Create(m.shared_path(), std::move(g).value());
}

}  // namespace mocap
