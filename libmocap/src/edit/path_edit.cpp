#include "mocap/edit/path_edit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "edit/curve_parts.h"
#include "edit/graph_ops.h"
#include "edit/smoothest.h"
#include "mocap/curve/closest_point.h"

namespace mocap {
namespace {

constexpr int kFalloffSamples = 12;
// The most intervals of the dense grid (every 1/240 s) a schedule-keeping move is built
// through: 2^20, a range of 73 minutes; a longer range gets a coarser grid (a take at a
// frame every 10^15 s would otherwise ask for 10^17 points).
constexpr int kMaxDenseIntervals = 1 << 20;

// Global parameter of a curve parameter: knot of the segment plus its local t.
double Global(const PiecewiseBezier3& q, CurveParameter p) {
  return q.knots()[static_cast<size_t>(p.segment)] + p.t * q.SegmentWidth(p.segment);
}

// The times at which the falloff is carried to u: evenly spaced ones and t itself (evenly
// spaced ones too close to t left out, so that no interval is a sliver).
std::vector<double> FalloffTimes(TimeRange r, double t) {
  const double step = r.Width() / kFalloffSamples;
  std::vector<double> times;
  for (int j = 0; j <= kFalloffSamples; ++j) {
    const double tj = r.start_s + step * j;
    if (j == 0 || j == kFalloffSamples || std::abs(tj - t) > 0.25 * step) times.push_back(tj);
  }
  times.push_back(t);
  std::sort(times.begin(), times.end());
  return times;
}

// The change D = S̄ - S over [a, b] for C2 ends: cubic Hermite through (dv, dd) at the
// times, except in the first and last intervals, where D is alpha (x - a)^3 + c (x - mid)+^3
// (mirrored at b), so that D, D' and D'' take the range ends' values 0, 0, 0 (at b: dv.back(),
// 0, 0) and D stays C2 at the interval's midpoint. D is linear in (dv, dd), so the opposite
// move's change is exactly -D.
internal::CurvePart<double> ChangeC2(const std::vector<double>& t, const std::vector<double>& dv,
                                     const std::vector<double>& dd) {
  const size_t n = t.size();
  internal::CurvePart<double> part;
  auto hermite = [&](double t0, double t1, double v0, double s0, double v1, double s1) {
    const double w = t1 - t0;
    if (part.knots.empty()) part.knots.push_back(t0);
    part.knots.push_back(t1);
    part.segments.push_back(Bezier1{{v0, v0 + s0 * w / 3.0, v1 - s1 * w / 3.0, v1}});
  };
  // x in [0, h] from the range's end: D = alpha x^3 + c (x - h/2)+^3 through value e and
  // slope g (with respect to x) at x = h.
  auto end_piece = [](double h, double e, double g, double* alpha, double* c) {
    *c = 8.0 * (g / (3.0 * h * h) - e / (h * h * h));
    *alpha = e / (h * h * h) - *c / 8.0;
  };
  for (size_t i = 0; i + 1 < n; ++i) {
    const double a = t[i], b = t[i + 1], h = b - a, mid = 0.5 * (a + b);
    if (i == 0 || i + 2 == n) {
      const bool first = i == 0;
      // Measured from the range's end, into the range.
      const double base = first ? 0.0 : dv.back();
      const double e = first ? dv[1] : dv[n - 2] - base;
      const double g = first ? dd[1] : -dd[n - 2];
      double alpha = 0.0, c = 0.0;
      end_piece(h, e, g, &alpha, &c);
      auto value = [&](double x) {
        return base + alpha * x * x * x + (x > 0.5 * h ? c * std::pow(x - 0.5 * h, 3) : 0.0);
      };
      auto slope = [&](double x) {
        return 3.0 * alpha * x * x + (x > 0.5 * h ? 3.0 * c * (x - 0.5 * h) * (x - 0.5 * h) : 0.0);
      };
      // In time: x = t - a (first) or b - t (last), so dD/dt = +-dD/dx.
      const double sign = first ? 1.0 : -1.0;
      auto x_of = [&](double tt) { return first ? tt - a : b - tt; };
      hermite(a, mid, value(x_of(a)), sign * slope(x_of(a)), value(x_of(mid)),
              sign * slope(x_of(mid)));
      hermite(mid, b, value(x_of(mid)), sign * slope(x_of(mid)), value(x_of(b)),
              sign * slope(x_of(b)));
      if (n == 2) break;  // one interval: both ends cannot be met; the caller avoids this
    } else {
      hermite(a, b, dv[i], dd[i], dv[i + 1], dd[i + 1]);
    }
  }
  return part;
}

// Keeping the duration: the object keeps its schedule along the path, at every
// time t' of the range at the same parameter u(t') = A⁻¹(S(t')) of the moved path, so
// S̄(t') = Ā(u(t')), and P̄(t') = P(t') + delta k F~(u(t')). Built through those values
// (with their exact slopes S'(t') |Q~'(u)| / |Q'(u)|) at the falloff's times and every
// 1/240 s: a monotone Hermite for C1 ends, S plus ChangeC2 for C2 ends. The falloff's own
// times among them make the opposite move rebuild the same falloff, so it restores the
// motion.
Result<MotionGraph> ScheduleKeepingGraph(const Motion& m, const PiecewiseBezier3& moved,
                                         const ArcLength& new_a, TimeRange r, double t,
                                         double length, Continuity continuity) {
  // The falloff's times (the range's ends and t among them) exactly, and a dense grid
  // between them.
  const std::vector<double> falloff = FalloffTimes(r, t);
  std::vector<double> kept = falloff;
  const int dense =
      static_cast<int>(std::clamp(std::ceil(r.Width() * 240.0), 1.0, double{kMaxDenseIntervals}));
  for (int i = 1; i < dense; ++i) {
    const double x = r.start_s + r.Width() * i / dense;
    const auto next = std::lower_bound(falloff.begin(), falloff.end(), x);
    const bool near = (next != falloff.end() && *next - x < 1e-6 * r.Width()) ||
                      (next != falloff.begin() && x - *(next - 1) < 1e-6 * r.Width());
    if (!near) kept.push_back(x);
  }
  std::sort(kept.begin(), kept.end());
  const PiecewiseBezier3& q = m.path().curve();
  std::vector<double> v(kept.size()), d(kept.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    const double u = Global(q, m.PathParameter(kept[i]));
    v[i] = new_a.Length(u);
    const double old_speed = q.Derivative(u).norm(), new_speed = moved.Derivative(u).norm();
    d[i] = m.graph().Velocity(kept[i]) * (old_speed > 0 ? new_speed / old_speed : 1.0);
  }
  internal::CurvePart<double> before, inside, after;
  if (Status s = internal::Cut(m.graph().curve(), r.start_s, r.end_s, &before, &inside, &after);
      !s.ok()) {
    return s;
  }
  const double grown = v.back() - inside.segments.back().b[3];
  for (Bezier1& seg : after.segments) {
    for (double& x : seg.b) x += grown;
  }
  // The range's ends keep their values and slopes exactly (Q is unchanged there).
  v.front() = inside.segments.front().b[0];
  internal::CurvePart<double> middle;
  if (continuity == Continuity::kC1) {
    middle = internal::MonotoneHermite(kept, std::move(v), std::move(d));
  } else {
    // C2 ends: S̄ = S + D, D through the changes at the kept times, with D, D' and D'' at the
    // ends those of the moved path's (0, 0, 0 at the start; the growth, 0, 0 at the end).
    Result<PiecewiseBezier1> inside_created =
        PiecewiseBezier1::Create(inside.knots, inside.segments);
    if (!inside_created.ok()) return inside_created.status();
    const PiecewiseBezier1& inside_curve = *inside_created;
    std::vector<double> dv(kept.size()), dd(kept.size());
    for (size_t i = 0; i < kept.size(); ++i) {
      dv[i] = v[i] - inside_curve.Evaluate(kept[i]);
      dd[i] = d[i] - inside_curve.Derivative(kept[i]);
    }
    dv.front() = 0.0;
    dv.back() = grown;
    dd.front() = dd.back() = 0.0;
    const internal::CurvePart<double> change = ChangeC2(kept, dv, dd);
    Result<PiecewiseBezier1> change_curve = PiecewiseBezier1::Create(change.knots, change.segments);
    if (!change_curve.ok()) return change_curve.status();
    Result<PiecewiseBezier1> sum = Add(inside_curve, *change_curve);
    if (!sum.ok()) return sum.status();
    middle = internal::CurvePart<double>{sum->knots(), sum->segments()};
  }
  Result<PiecewiseBezier1> joined = internal::Join<double>({&before, &middle, &after});
  if (!joined.ok()) return joined.status();
  Result<MotionGraph> g = MotionGraph::FromCurve(std::move(joined).value());
  if (!g.ok()) return g;
  if (g->curve().segments().back().b[3] > length * (1 + 1e-9))
    return Status(ErrorCode::kInvalidArgument, "the object would leave its path");
  return g;
}

// F~ over [ua, ub]: the falloff of time carried to u, through (u_j, F(x_j)) with zero
// slope (and for C2 zero curvature) at the ends.
Result<PiecewiseBezier1> FalloffInU(const Motion& m, const PiecewiseBezier1& f, TimeRange r,
                                    double t, Continuity c) {
  const PiecewiseBezier3& q = m.path().curve();
  const std::vector<double> times = FalloffTimes(r, t);
  std::vector<double> u, v;
  const double u_end = Global(q, m.PathParameter(r.end_s));
  double min_gap = 0.0;
  for (double ti : times) {
    const double ui = Global(q, m.PathParameter(ti));
    if (u.empty()) min_gap = 1e-3 * (u_end - ui) / kFalloffSamples;
    // Where the object stood still it passes no new parameter: nothing to carry.
    if (!u.empty() && !(ui > u.back() + min_gap) && ti != t) continue;
    if (!u.empty() && !(ui > u.back()))
      return Status(ErrorCode::kInvalidArgument,
                    "spatial_translate: the object does not move along its path at time_s");
    u.push_back(ui);
    v.push_back(f.Evaluate((ti - r.start_s) / r.Width()));
  }
  if (u.size() < 3)
    return Status(ErrorCode::kInvalidArgument,
                  "spatial_translate: the object does not move along its path in range_s");
  // Extra knots in the end intervals give the end conditions room.
  std::vector<double> knots = {u[0], 0.5 * (u[0] + u[1])};
  knots.insert(knots.end(), u.begin() + 1, u.end() - 1);
  knots.push_back(0.5 * (u[u.size() - 2] + u.back()));
  knots.push_back(u.back());
  std::vector<internal::Condition> conditions;
  const int order = c == Continuity::kC2 ? 2 : 1;
  const int last = static_cast<int>(knots.size()) - 1;
  for (int o = 0; o <= order; ++o) {
    conditions.push_back({0, o, 0.0});
    conditions.push_back({last, o, 0.0});
  }
  for (size_t j = 1; j + 1 < u.size(); ++j)
    conditions.push_back({static_cast<int>(j) + 1, 0, v[j]});
  return internal::Smoothest(knots, order, conditions);
}

}  // namespace

CurveParameter ClosestPathParameter(const MotionPath& path, const Eigen::Vector3d& p) {
  CurveParameter best{0, 0.0};
  double best_d = std::numeric_limits<double>::infinity();
  const PiecewiseBezier3& q = path.curve();
  for (int k = 0; k < q.SegmentCount(); ++k) {
    const PowerCubic b(q.segment(k));
    for (double start : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      double d = 0.0;
      const double u = ProjectOnCubic(b, p, start, &d);
      if (d < best_d) best_d = d, best = CurveParameter{k, u};
    }
  }
  return best;
}

bool IsOnPath(const MotionPath& path, const Eigen::Vector3d& p, double tolerance_mm) {
  return (path.Position(ClosestPathParameter(path, p)) - p).norm() <= tolerance_mm;
}

Result<SpatialTranslation> SpatialTranslation::Prepare(const Motion& m, double t, TimeRange r,
                                                       Keep keep, const EditOptions& o) {
  if (!(r.end_s > r.start_s) || r.start_s < m.StartTime() || r.end_s > m.EndTime()) {
    return Status(ErrorCode::kInvalidArgument,
                  "spatial_translate: range_s must be a non-empty part of the motion's time span");
  }
  if (!(t > r.start_s && t < r.end_s))
    return Status(ErrorCode::kInvalidArgument, "spatial_translate: time_s must lie inside range_s");
  if (Status s = o.Validate(); !s.ok())
    return Status(s.code(), "spatial_translate: " + s.message());
  Result<PiecewiseBezier1> f =
      PositionalDisplacement((t - r.start_s) / r.Width(), o.shape, o.continuity);
  if (!f.ok()) return Status(f.status().code(), "spatial_translate: " + f.status().message());
  Result<PiecewiseBezier1> falloff = FalloffInU(m, *f, r, t, o.continuity);
  if (!falloff.ok()) return falloff.status();
  SpatialTranslation prepared;
  prepared.motion_ = &m;
  prepared.t_ = t;
  prepared.range_ = r;
  prepared.keep_ = keep;
  prepared.options_ = o;
  prepared.u_t_ = Global(m.path().curve(), m.PathParameter(t));
  const double k = 1.0 / falloff->Evaluate(prepared.u_t_);
  std::vector<Bezier1> scaled = falloff->segments();
  for (Bezier1& seg : scaled) {
    for (double& b : seg.b) b *= k;
  }
  prepared.falloff_ = PiecewiseBezier1(falloff->knots(), std::move(scaled));
  return prepared;
}

Result<Motion> SpatialTranslation::Apply(const Eigen::Vector3d& delta) const {
  if (motion_ == nullptr)
    return Status(ErrorCode::kInvalidArgument, "spatial_translate: applied before it was prepared");
  const Motion& m = *motion_;
  const TimeRange r = range_;
  const EditOptions& o = options_;
  const PiecewiseBezier3& q = m.path().curve();
  // delta k F~ as a 3D curve over [u_alpha, u_beta], added exactly there.
  std::vector<Bezier3> segments;
  segments.reserve(falloff_.segments().size());
  for (const Bezier1& seg : falloff_.segments()) {
    Bezier3 b;
    for (int i = 0; i < 4; ++i) b.b[static_cast<size_t>(i)] = seg.b[static_cast<size_t>(i)] * delta;
    segments.push_back(b);
  }
  Result<PiecewiseBezier3> displaced =
      internal::AddOver(q, PiecewiseBezier3(falloff_.knots(), std::move(segments)));
  if (!displaced.ok()) return displaced.status();
  MotionPath path(*displaced, m.path());  // only the displaced stretch's tables are built
  // Where the object must be on the new path, and the range's new length.
  const ArcLength& old_a = m.path().arc_length();
  const ArcLength& new_a = path.arc_length();
  const double ua = falloff_.StartKnot(), ub = falloff_.EndKnot();
  const double old_range = old_a.Length(ub) - old_a.Length(ua),
               new_range = new_a.Length(ub) - new_a.Length(ua);
  if (!(old_range > 0))
    return Status(ErrorCode::kInvalidArgument,
                  "spatial_translate: the object does not move along its path in range_s");
  const double factor = new_range / old_range;
  const double s_goal = new_a.Length(u_t_);
  // The object covers the range from where it was: S before the range and the distances
  // inside it keep their place on the path (A is unchanged before u_alpha).
  if (keep_ == Keep::kDuration) {
    Result<MotionGraph> graph =
        ScheduleKeepingGraph(m, *displaced, new_a, r, t_, path.Length(), o.continuity);
    if (!graph.ok())
      return Status(graph.status().code(), "spatial_translate: " + graph.status().message());
    return Motion::Create(std::move(path), std::move(graph).value());
  }
  const PiecewiseBezier1& s = m.graph().curve();
  Result<MotionGraph> scaled = keep_ == Keep::kDuration
                                   ? internal::ScaledGraph(s, path.Length(), r, 1.0, factor, o)
                                   : internal::ScaledGraph(s, path.Length(), r, factor, factor, o);
  if (!scaled.ok())
    return Status(scaled.status().code(), "spatial_translate: " + scaled.status().message());
  const TimeRange new_range_s{r.start_s,
                              keep_ == Keep::kDuration ? r.end_s : r.start_s + factor * r.Width()};
  if (!(t_ < new_range_s.end_s)) {
    return Status(ErrorCode::kInvalidArgument,
                  "spatial_translate: keeping the velocity shortens range_s to before time_s; keep "
                  "the duration instead");
  }
  const double nudge = s_goal - scaled->Distance(t_);
  Result<MotionGraph> graph =
      internal::TranslatedGraph(scaled->curve(), path.Length(), t_, nudge, new_range_s, o);
  if (!graph.ok()) {
    return Status(graph.status().code(), "spatial_translate: delta_mm too large for this range (" +
                                             graph.status().message() +
                                             "); use a smaller move or a wider range");
  }
  return Motion::Create(std::move(path), std::move(graph).value());
}

Result<Motion> SpatialTranslate(const Motion& m, double t, const Eigen::Vector3d& delta,
                                TimeRange r, Keep keep, const EditOptions& o) {
  Result<SpatialTranslation> prepared = SpatialTranslation::Prepare(m, t, r, keep, o);
  if (!prepared.ok()) return prepared.status();
  return prepared->Apply(delta);
}

Status ReachOptions::Validate() const {
  if (Status s = edit.Validate(); !s.ok()) return s;
  if (!(on_path_mm >= 0.0) || !std::isfinite(on_path_mm))
    return Status(ErrorCode::kInvalidArgument, "on_path_mm must be a finite distance, >= 0");
  return Status::Ok();
}

Result<Motion> Reach(const Motion& m, double t, const Eigen::Vector3d& target, TimeRange r,
                     Keep keep, const ReachOptions& o) {
  if (Status s = o.Validate(); !s.ok()) return Status(s.code(), "reach: " + s.message());
  if (IsOnPath(m.path(), target, o.on_path_mm)) {
    const double delta = m.path().arc_length().Length(ClosestPathParameter(m.path(), target)) -
                         m.graph().Distance(t);
    return TemporalTranslate(m, t, delta, r, o.edit);
  }
  return SpatialTranslate(m, t, target - m.Position(t), r, keep, o.edit);
}

}  // namespace mocap
