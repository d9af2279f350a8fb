#include "mocap/edit/time_warp.h"

#include "edit/curve_parts.h"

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

double TimeWarp::Derivative(double t) const {
  if (t <= range_.start_s || t >= range_.end_s) return 1.0;
  const double v = original_.Velocity((*this)(t));
  return v > 0 ? edited_.Velocity(t) / v : 1.0;
}

double TimeWarp::Forward(double t) const { return t <= range_.start_s ? t : t + shift_; }

Result<Motion> ShiftedInTime(const Motion& m, double dt) {
  std::vector<double> knots = m.graph().curve().knots();
  for (double& k : knots) k += dt;
  Result<PiecewiseBezier1> moved = PiecewiseBezier1::Create(std::move(knots), m.graph().curve().segments());
  if (!moved.ok()) return moved.status();
  Result<MotionGraph> g = MotionGraph::FromCurve(std::move(moved).value());
  if (!g.ok()) return g.status();
  return Motion::Create(m.shared_path(), std::move(g).value());
}

namespace {

// The whole motion resampled through the warp at the frames: for a piece that starts or
// ends inside the range.
Result<Motion> Resampled(const Motion& m, const TimeWarp& warp, double rate_hz) {
  const FrameTimes frames = FrameTimesWithin(warp.Forward(m.StartTime()), warp.Forward(m.EndTime()), rate_hz);
  if (frames.count < 2) return Status(ErrorCode::kInvalidArgument, "a warped motion needs at least two frames");
  std::vector<double> t(static_cast<size_t>(frames.count)), s(static_cast<size_t>(frames.count));
  for (int64_t i = 0; i < frames.count; ++i) {
    t[static_cast<size_t>(i)] = frames.Time(i);
    s[static_cast<size_t>(i)] = m.graph().Distance(warp(frames.Time(i)));
  }
  for (size_t i = 1; i < s.size(); ++i) s[i] = std::max(s[i], s[i - 1]);  // rounding of the inverse
  Result<MotionGraph> g = MotionGraph::FromSamples(t, s);
  if (!g.ok()) return g.status();
  return Motion::Create(m.shared_path(), std::move(g).value());
}

}  // namespace

Result<Motion> WarpMotion(const Motion& m, const TimeWarp& warp, double rate_hz) {
  const TimeRange& r = warp.range();
  const double old_end = r.end_s - warp.shift_s();
  if (m.EndTime() <= r.start_s) return m;                              // before the range
  if (m.StartTime() >= old_end) return ShiftedInTime(m, warp.shift_s());  // after it
  if (m.StartTime() > r.start_s || m.EndTime() < old_end) return Resampled(m, warp, rate_hz);
  internal::CurvePart<double> before, inside, after;
  internal::Cut(m.graph().curve(), r.start_s, old_end, &before, &inside, &after);
  for (double& k : after.knots) k += warp.shift_s();
  // The range: Hermite through the warped values at its ends and the frames inside.
  std::vector<double> t = {r.start_s};
  const FrameTimes frames = FrameTimesWithin(r.start_s, r.end_s, rate_hz);
  for (int64_t i = 0; i < frames.count; ++i) {
    const double ti = frames.Time(i);
    if (ti > t.back() + 1e-9 / rate_hz && ti < r.end_s - 1e-9 / rate_hz) t.push_back(ti);
  }
  t.push_back(r.end_s);
  const size_t n = t.size();
  std::vector<double> v(n), d(n);
  for (size_t i = 0; i < n; ++i) {
    const double old_t = i == 0 ? r.start_s : (i + 1 == n ? old_end : warp(t[i]));
    v[i] = m.graph().Distance(old_t);
    d[i] = m.graph().Velocity(old_t) * warp.Derivative(t[i]);
  }
  const internal::CurvePart<double> middle = internal::MonotoneHermite(t, std::move(v), std::move(d));
  Result<PiecewiseBezier1> joined = internal::Join<double>({&before, &middle, &after});
  if (!joined.ok()) return joined.status();
  Result<MotionGraph> g = MotionGraph::FromCurve(std::move(joined).value());
  if (!g.ok()) return g.status();
  return Motion::Create(m.shared_path(), std::move(g).value());
}

}  // namespace mocap
