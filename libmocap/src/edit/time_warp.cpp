#include "mocap/edit/time_warp.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "edit/curve_parts.h"
#include "internal/number_text.h"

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

Result<TimeWarp> TimeWarp::FromEdit(const MotionGraph& original, const MotionGraph& edited,
                                    TimeRange new_range) {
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
    const double s =
        original.Distance(new_range.start_s + (old_end - new_range.start_s) * i / samples);
    if (!(s > last)) {
      return Status(ErrorCode::kInvalidArgument,
                    "timing edits on several markers follow the first marker's timing, which "
                    "stands still in range_s; "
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
  return Derivative(t, (*this)(t));
}

double TimeWarp::Derivative(double t, double old_t) const {
  if (t <= range_.start_s || t >= range_.end_s) return 1.0;
  const double v = original_.Velocity(old_t);
  return v > 0 ? edited_.Velocity(t) / v : 1.0;
}

std::pair<double, double> WarpMemo::At(double t) {
  uint64_t key = 0;
  std::memcpy(&key, &t, sizeof key);
  auto [it, added] = values_.try_emplace(key);
  if (added) {
    const double old_t = (*warp_)(t);
    it->second = {old_t, warp_->Derivative(t, old_t)};
  }
  return it->second;
}

double TimeWarp::Forward(double t) const {
  if (t <= range_.start_s) return t;
  if (t >= range_.end_s - shift_) return t + shift_;
  // Inside: the first new time at which the edited reference has come as far as the
  // original had at t (S strictly increasing there, so w of it is t).
  return InverseDistance(edited_, original_.Distance(t), range_.start_s, range_.end_s);
}

Result<TimeWarp> TimeWarp::FromTimeScale(TimeRange range, double factor,
                                         const EditOptions& options) {
  if (!(range.end_s > range.start_s))
    return Status(ErrorCode::kInvalidArgument, "time_scale: range_s is empty");
  if (Status s = options.Validate(); !s.ok()) return Status(s.code(), "time_scale: " + s.message());
  // The clock as a motion: one mm a millisecond along a straight line, over the range and
  // as much again on either side, so that both of the scale's end corrections are made.
  const double margin = range.Width();
  const double t0 = range.start_s - margin, t1 = range.end_s + margin;
  const double length = 1000.0 * (t1 - t0);
  const Eigen::Vector3d a = Eigen::Vector3d::Zero(), b(length, 0.0, 0.0);
  if (!(t1 > t0) || !std::isfinite(length)) {
    return Status(ErrorCode::kInvalidArgument,
                  "time_scale: range_s [" + internal::NumberText(range.start_s) + ", " +
                      internal::NumberText(range.end_s) + "] s is too narrow or too long for " +
                      "the take's clock");
  }
  MotionPath line{PiecewiseBezier3({Bezier3{{a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b}}})};
  Result<PiecewiseBezier1> tick_curve = PiecewiseBezier1::Create(
      {t0, t1}, {Bezier1{{0.0, length / 3.0, 2.0 * length / 3.0, length}}});
  if (!tick_curve.ok()) return tick_curve.status();
  Result<MotionGraph> ticks = MotionGraph::FromCurve(std::move(tick_curve).value());
  if (!ticks.ok()) return ticks.status();
  Result<Motion> clock = Motion::Create(std::move(line), std::move(ticks).value());
  if (!clock.ok()) return clock.status();
  Result<Motion> scaled = TimeScale(*clock, range, factor, options);
  if (!scaled.ok())
    return Status(scaled.status().code(), "the take's clock: " + scaled.status().message());
  TimeRange new_range = range;
  new_range.end_s += scaled->EndTime() - clock->EndTime();
  return FromEdit(clock->graph(), scaled->graph(), new_range);
}

Result<Motion> ShiftedInTime(const Motion& m, double dt) {
  std::vector<double> knots = m.graph().curve().knots();
  for (double& k : knots) k += dt;
  Result<PiecewiseBezier1> moved =
      PiecewiseBezier1::Create(std::move(knots), m.graph().curve().segments());
  if (!moved.ok()) return moved.status();
  Result<MotionGraph> g = MotionGraph::FromCurve(std::move(moved).value());
  if (!g.ok()) return g.status();
  return Motion::Create(m.shared_path(), std::move(g).value());
}

Result<Motion> WarpMotion(const Motion& m, const TimeWarp& warp, double rate_hz, WarpMemo* memo) {
  if (memo != nullptr && &memo->warp() != &warp) memo = nullptr;
  const TimeRange& r = warp.range();
  const double old_end = r.end_s - warp.shift_s();
  if (m.EndTime() <= r.start_s) return m;                                 // before the range
  if (m.StartTime() >= old_end) return ShiftedInTime(m, warp.shift_s());  // after it
  // The part of the motion inside the range: old times [u0, u1], new times [t0, t1]. A
  // motion that starts (or ends) inside the range starts (ends) at the warped time of its
  // own start (end).
  const bool starts_inside = m.StartTime() > r.start_s, ends_inside = m.EndTime() < old_end;
  const double u0 = starts_inside ? m.StartTime() : r.start_s;
  const double u1 = ends_inside ? m.EndTime() : old_end;
  const double t0 = starts_inside ? warp.Forward(u0) : r.start_s;
  const double t1 = ends_inside ? warp.Forward(u1) : r.end_s;
  if (!(t1 - t0 > 1e-9)) {
    return Status(ErrorCode::kInvalidArgument,
                  "the warp squeezes the motion's part [" + internal::NumberText(u0) + ", " +
                      internal::NumberText(u1) + "] s inside the range into less than 1 ns");
  }
  internal::CurvePart<double> before, inside, after;
  if (Status s = internal::Cut(m.graph().curve(), u0, u1, &before, &inside, &after); !s.ok())
    return s;
  for (double& k : after.knots) k += warp.shift_s();
  // Over [t0, t1]: Hermite through the warped values at its ends and the frames inside.
  std::vector<double> t = {t0};
  const FrameTimes frames = FrameTimesWithin(t0, t1, rate_hz);
  for (int64_t i = 0; i < frames.count; ++i) {
    const double ti = frames.Time(i);
    if (ti > t.back() + 1e-9 / rate_hz && ti < t1 - 1e-9 / rate_hz) t.push_back(ti);
  }
  t.push_back(t1);
  const size_t n = t.size();
  std::vector<double> v(n), d(n);
  for (size_t i = 0; i < n; ++i) {
    const auto [w, dw] = memo != nullptr
                             ? memo->At(t[i])
                             : std::pair<double, double>{warp(t[i]), warp.Derivative(t[i])};
    const double old_t = i == 0 ? u0 : (i + 1 == n ? u1 : std::clamp(w, u0, u1));
    v[i] = m.graph().Distance(old_t);
    d[i] = m.graph().Velocity(old_t) * dw;
  }
  const internal::CurvePart<double> middle =
      internal::MonotoneHermite(t, std::move(v), std::move(d));
  Result<PiecewiseBezier1> joined = internal::Join<double>({&before, &middle, &after});
  if (!joined.ok()) return joined.status();
  Result<MotionGraph> g = MotionGraph::FromCurve(std::move(joined).value());
  if (!g.ok()) return g.status();
  return Motion::Create(m.shared_path(), std::move(g).value());
}

}  // namespace mocap
