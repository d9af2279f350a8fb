#include "mocap/edit/graph_edit.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "edit/curve_parts.h"
#include "edit/graph_ops.h"

namespace mocap {
namespace {

// A number for a message: as short as it is exact to 10 digits.
std::string Num(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

using Piece = internal::CurvePart<double>;
using internal::AddOver;
using internal::Cut;

// Knots t -> t0 + time_scale (t - t0) + shift, values v -> v0 + value_scale (v - v0) + value_shift.
void Transform(Piece* p, double t0, double time_scale, double shift, double v0, double value_scale,
               double value_shift) {
  for (double& k : p->knots) k = t0 + time_scale * (k - t0) + shift;
  for (Bezier1& seg : p->segments) {
    for (double& v : seg.b) v = v0 + value_scale * (v - v0) + value_shift;
  }
}

// f on [0, 1] mapped to [t0, t1] and scaled; fails when [t0, t1] is too narrow for f's
// knots to stay apart in doubles.
Result<PiecewiseBezier1> OnTime(const PiecewiseBezier1& f, double t0, double t1, double scale) {
  std::vector<double> knots;
  for (size_t i = 0; i < f.knots().size(); ++i) {
    knots.push_back(i == 0 ? t0 : (i + 1 == f.knots().size() ? t1 : t0 + f.knots()[i] * (t1 - t0)));
  }
  std::vector<Bezier1> segments = f.segments();
  for (Bezier1& seg : segments) {
    for (double& v : seg.b) v *= scale;
  }
  Result<PiecewiseBezier1> on_time =
      PiecewiseBezier1::Create(std::move(knots), std::move(segments));
  if (!on_time.ok()) {
    return Status(ErrorCode::kInvalidArgument,
                  "the range [" + Num(t0) + ", " + Num(t1) + "] s is too narrow for the " +
                      "displacement's knots to stay apart at this clock reading");
  }
  return on_time;
}

// c + f(t0..t1) scale, as AddOver.
Result<PiecewiseBezier1> AddOnTime(const PiecewiseBezier1& c, const PiecewiseBezier1& f, double t0,
                                   double t1, double scale) {
  Result<PiecewiseBezier1> d = OnTime(f, t0, t1, scale);
  if (!d.ok()) return d.status();
  return AddOver(c, *d);
}

// One-sided derivatives of order 1 or 2 of a piece at its start or end (in time).
double EndDerivative(const Piece& p, int order, bool at_end) {
  const Bezier1& seg = at_end ? p.segments.back() : p.segments.front();
  const double h =
      at_end ? p.knots[p.knots.size() - 1] - p.knots[p.knots.size() - 2] : p.knots[1] - p.knots[0];
  const double t = at_end ? 1.0 : 0.0;
  return order == 1 ? seg.Derivative(t) / h : seg.SecondDerivative(t) / (h * h);
}

Status CheckRange(const MotionGraph& m, const TimeRange& r, const char* tool) {
  if (!(r.end_s > r.start_s))
    return Status(ErrorCode::kInvalidArgument, std::string(tool) + ": range_s [" + Num(r.start_s) +
                                                   ", " + Num(r.end_s) + "] is empty");
  if (r.start_s < m.StartTime() || r.end_s > m.EndTime()) {
    return Status(ErrorCode::kInvalidArgument,
                  std::string(tool) + ": range_s [" + Num(r.start_s) + ", " + Num(r.end_s) +
                      "] must lie within the motion's time span [" + Num(m.StartTime()) + ", " +
                      Num(m.EndTime()) + "] s");
  }
  return Status::Ok();
}

Status CheckTime(const TimeRange& r, double t, const char* tool) {
  if (!(t > r.start_s && t < r.end_s)) {
    return Status(ErrorCode::kInvalidArgument, std::string(tool) + ": time_s " + Num(t) +
                                                   " must lie inside range_s (" + Num(r.start_s) +
                                                   ", " + Num(r.end_s) + ")");
  }
  return Status::Ok();
}

Status CheckOptions(const EditOptions& o, const char* tool) {
  if (Status s = o.Validate(); !s.ok())
    return Status(s.code(), std::string(tool) + ": " + s.message());
  return Status::Ok();
}

// A graph for parameter value p; an error when S would decrease or leave [0, L].
using GraphFor = std::function<Result<MotionGraph>(double)>;

Result<MotionGraph> Checked(Result<PiecewiseBezier1> curve, double length) {
  if (!curve.ok()) return curve.status();
  Result<MotionGraph> g = MotionGraph::FromCurve(std::move(curve).value());
  if (!g.ok()) return g;
  const double tolerance = 1e-9 * std::max(length, 1.0);
  if (g->curve().segment(0).b[0] < -tolerance ||
      g->curve().segments().back().b[3] > length + tolerance) {
    return Status(ErrorCode::kInvalidArgument, "the object would leave its path");
  }
  return g;
}

// The allowed interval for a message: "[lo, hi]", its open ends named as such ("(0, 2.5]"
// for a factor that any positive value below 2.5 keeps valid, never "[-inf, 2.5]").
std::string Interval(double lo, double hi, double lower_limit) {
  const bool open_below = !std::isfinite(lo) || lo <= lower_limit;
  std::string text = open_below && std::isfinite(lower_limit) ? "(" + Num(lower_limit) + ", "
                     : open_below                             ? "(-inf, "
                                                              : "[" + Num(lo) + ", ";
  return text + (std::isfinite(hi) ? Num(hi) + "]" : "inf)");
}

// Applies `graph_for(requested)`; when that is refused, finds the interval around
// `identity` (where the motion is unchanged, always allowed) that the parameter may take,
// by bisection, and fails naming it, or applies the nearest end of it when clamping.
// `lower_limit` bounds the search below (a factor must stay positive).
Result<MotionGraph> Apply(const GraphFor& graph_for, double identity, double requested,
                          double lower_limit, const char* tool, const std::string& parameter,
                          bool clamp) {
  Result<MotionGraph> g = graph_for(requested);
  if (!g.ok()) {
    auto valid = [&](double p) { return graph_for(p).ok(); };
    // The boundary between a valid a and an invalid b.
    auto boundary = [&](double a, double b) {
      for (int i = 0; i < 100 && a != b; ++i) {
        const double mid = 0.5 * (a + b);
        if (mid == a || mid == b) break;
        (valid(mid) ? a : b) = mid;
      }
      return a;
    };
    // Each side: the first invalid value by doubling the step from the identity.
    auto side = [&](double direction) {
      double step = std::max(1e-6, std::abs(requested - identity));
      for (int i = 0; i < 60; ++i) {
        double p = identity + direction * step;
        if (p <= lower_limit) p = lower_limit + (identity - lower_limit) * std::pow(0.5, i + 1);
        if (!valid(p)) return boundary(identity, p);
        if (p <= lower_limit + 1e-300 || step > 1e12)
          return std::numeric_limits<double>::infinity() * direction;
        step *= 2;
      }
      return std::numeric_limits<double>::infinity() * direction;
    };
    const double lo = side(-1.0), hi = side(+1.0);
    const double nearest = requested < identity ? lo : hi;
    if (!clamp || !std::isfinite(nearest)) {
      return Status(ErrorCode::kInvalidArgument,
                    std::string(tool) + ": " + parameter + " = " + Num(requested) +
                        " would make the object run backwards or leave its path (" +
                        g.status().message() + "); allowed: " + Interval(lo, hi, lower_limit));
    }
    g = graph_for(nearest);
    if (!g.ok()) return g.status();
  }
  return g;
}

// The motion with the edited graph (its path kept and shared).
Result<Motion> WithGraph(const Motion& m, Result<MotionGraph> g) {
  if (!g.ok()) return g.status();
  return Motion::Create(m.shared_path(), std::move(g).value());
}

}  // namespace

Status EditOptions::Validate() const {
  for (const auto& [v, name] :
       {std::pair{shape.k, "shape k"}, {shape.b1, "shape b1"}, {shape.b2, "shape b2"}}) {
    if (!(v >= 0.0 && v <= 1.0))
      return Status(ErrorCode::kInvalidArgument,
                    std::string(name) + " must lie in [0, 1], got " + Num(v));
  }
  if (continuity != Continuity::kC1 && continuity != Continuity::kC2)
    return Status(ErrorCode::kInvalidArgument, "continuity must be C1 or C2");
  if (!(correction_k > 0.0 && correction_k <= 0.5))
    return Status(ErrorCode::kInvalidArgument,
                  "correction_k must lie in (0, 0.5], got " + Num(correction_k));
  return Status::Ok();
}

Result<MotionGraph> TemporalTranslateGraph(const MotionGraph& m, PathLength length, double t,
                                           double delta, TimeRange r, const EditOptions& o) {
  if (Status s = CheckRange(m, r, "temporal_translate"); !s.ok()) return s;
  if (Status s = CheckTime(r, t, "temporal_translate"); !s.ok()) return s;
  if (Status s = CheckOptions(o, "temporal_translate"); !s.ok()) return s;
  Result<PiecewiseBezier1> f =
      PositionalDisplacement((t - r.start_s) / r.Width(), o.shape, o.continuity);
  if (!f.ok()) return Status(f.status().code(), "temporal_translate: " + f.status().message());
  const PiecewiseBezier1& s = m.curve();
  const GraphFor graph_for = [&](double d) {
    return Checked(AddOnTime(s, *f, r.start_s, r.end_s, d), length.value);
  };
  return Apply(graph_for, 0.0, delta, -std::numeric_limits<double>::infinity(),
               "temporal_translate", std::string("delta_") + length.unit, o.clamp);
}

Result<MotionGraph> ChangeVelocityGraph(const MotionGraph& m, PathLength length, double t,
                                        double dv, TimeRange r, const EditOptions& o) {
  if (Status s = CheckRange(m, r, "velocity"); !s.ok()) return s;
  if (Status s = CheckTime(r, t, "velocity"); !s.ok()) return s;
  if (Status s = CheckOptions(o, "velocity"); !s.ok()) return s;
  Result<PiecewiseBezier1> g = VelocityDisplacement((t - r.start_s) / r.Width(), o.continuity);
  if (!g.ok()) return Status(g.status().code(), "velocity: " + g.status().message());
  const PiecewiseBezier1& s = m.curve();
  const GraphFor graph_for = [&](double v) {
    return Checked(AddOnTime(s, *g, r.start_s, r.end_s, v * r.Width()), length.value);
  };
  return Apply(graph_for, 0.0, dv, -std::numeric_limits<double>::infinity(), "velocity",
               std::string("delta_") + length.unit + "_per_s", o.clamp);
}

Result<Motion> TemporalTranslate(const Motion& m, double t, double delta, TimeRange r,
                                 const EditOptions& o) {
  return WithGraph(m, TemporalTranslateGraph(m.graph(), {m.path().Length(), "mm"}, t, delta, r, o));
}

Result<Motion> ChangeVelocity(const Motion& m, double t, double dv, TimeRange r,
                              const EditOptions& o) {
  return WithGraph(m, ChangeVelocityGraph(m.graph(), {m.path().Length(), "mm"}, t, dv, r, o));
}

namespace internal {

Result<MotionGraph> ScaledGraph(const PiecewiseBezier1& s, double length, TimeRange r,
                                double time_factor, double distance_factor, const EditOptions& o) {
  if (!(time_factor > 0) || !(distance_factor > 0))
    return Status(ErrorCode::kInvalidArgument, "factor must be positive");
  Piece before, inside, after;
  if (Status c = Cut(s, r.start_s, r.end_s, &before, &inside, &after); !c.ok()) return c;
  const double s_start = inside.segments.front().b[0], s_end = inside.segments.back().b[3];
  const double dt = (time_factor - 1.0) * r.Width();
  const double ds = (distance_factor - 1.0) * (s_end - s_start);
  // One-sided derivatives of the original at the range ends.
  const bool has_before = !before.segments.empty(), has_after = !after.segments.empty();
  const double v_in0 = EndDerivative(inside, 1, false), v_in1 = EndDerivative(inside, 1, true);
  const double a_in0 = EndDerivative(inside, 2, false), a_in1 = EndDerivative(inside, 2, true);
  const double v_before =
      has_before ? EndDerivative(before, 1, true) : v_in0 * distance_factor / time_factor;
  const double a_before = has_before ? EndDerivative(before, 2, true)
                                     : a_in0 * distance_factor / (time_factor * time_factor);
  const double v_after =
      has_after ? EndDerivative(after, 1, false) : v_in1 * distance_factor / time_factor;
  const double a_after = has_after ? EndDerivative(after, 2, false)
                                   : a_in1 * distance_factor / (time_factor * time_factor);
  Transform(&inside, r.start_s, time_factor, 0.0, s_start, distance_factor, 0.0);
  Transform(&after, 0.0, 1.0, dt, 0.0, 1.0, ds);
  Result<PiecewiseBezier1> joined = internal::Join<double>({&before, &inside, &after});
  if (!joined.ok()) return joined.status();
  // The scaled piece's derivatives at its ends are v distance_factor / time_factor (and
  // a distance_factor / time_factor^2); the correction makes up the difference, in the
  // correction's own parameter over the new range of width w.
  const double w = time_factor * r.Width();
  const double q1 = distance_factor / time_factor,
               q2 = distance_factor / (time_factor * time_factor);
  const double d0 = w * (v_before - q1 * v_in0), d1 = w * (v_after - q1 * v_in1);
  const double e0 = w * w * (a_before - q2 * a_in0), e1 = w * w * (a_after - q2 * a_in1);
  const double scale =
      std::max({std::abs(v_in0), std::abs(v_in1), std::abs(v_before), std::abs(v_after), 1.0});
  const bool needed =
      std::abs(d0) + std::abs(d1) > 1e-12 * scale * w ||
      (o.continuity == Continuity::kC2 && std::abs(e0) + std::abs(e1) > 1e-12 * scale * w);
  PiecewiseBezier1 result = std::move(joined).value();
  if (needed) {
    Result<PiecewiseBezier1> f = EndCorrection(d0, d1, e0, e1, o.correction_k, o.continuity);
    if (!f.ok()) return f.status();
    Result<PiecewiseBezier1> sum = AddOnTime(result, *f, r.start_s, r.start_s + w, 1.0);
    if (!sum.ok()) return sum.status();
    result = std::move(sum).value();
  }
  return Checked(std::move(result), length);
}

Result<MotionGraph> TranslatedGraph(const PiecewiseBezier1& s, double length, double t,
                                    double delta, TimeRange r, const EditOptions& o) {
  Result<PiecewiseBezier1> f =
      PositionalDisplacement((t - r.start_s) / r.Width(), o.shape, o.continuity);
  if (!f.ok()) return f.status();
  return Checked(AddOnTime(s, *f, r.start_s, r.end_s, delta), length);
}

}  // namespace internal

Result<MotionGraph> TimeScaleGraph(const MotionGraph& m, PathLength length, TimeRange r,
                                   double factor, const EditOptions& o) {
  if (Status s = CheckRange(m, r, "time_scale"); !s.ok()) return s;
  if (Status s = CheckOptions(o, "time_scale"); !s.ok()) return s;
  const GraphFor graph_for = [&](double f) {
    return internal::ScaledGraph(m.curve(), length.value, r, f, 1.0, o);
  };
  return Apply(graph_for, 1.0, factor, 0.0, "time_scale", "factor", o.clamp);
}

Result<MotionGraph> ArcLengthScaleGraph(const MotionGraph& m, PathLength length, TimeRange r,
                                        double factor, const EditOptions& o) {
  if (Status s = CheckRange(m, r, "arc_length_scale"); !s.ok()) return s;
  if (Status s = CheckOptions(o, "arc_length_scale"); !s.ok()) return s;
  const GraphFor graph_for = [&](double f) {
    return internal::ScaledGraph(m.curve(), length.value, r, 1.0, f, o);
  };
  return Apply(graph_for, 1.0, factor, 0.0, "arc_length_scale", "factor", o.clamp);
}

Result<MotionGraph> TimeArcLengthScaleGraph(const MotionGraph& m, PathLength length, TimeRange r,
                                            double factor, const EditOptions& o) {
  if (Status s = CheckRange(m, r, "time_arc_length_scale"); !s.ok()) return s;
  if (Status s = CheckOptions(o, "time_arc_length_scale"); !s.ok()) return s;
  const GraphFor graph_for = [&](double f) {
    return internal::ScaledGraph(m.curve(), length.value, r, f, f, o);
  };
  return Apply(graph_for, 1.0, factor, 0.0, "time_arc_length_scale", "factor", o.clamp);
}

Result<Motion> TimeScale(const Motion& m, TimeRange r, double factor, const EditOptions& o) {
  return WithGraph(m, TimeScaleGraph(m.graph(), {m.path().Length(), "mm"}, r, factor, o));
}

Result<Motion> ArcLengthScale(const Motion& m, TimeRange r, double factor, const EditOptions& o) {
  return WithGraph(m, ArcLengthScaleGraph(m.graph(), {m.path().Length(), "mm"}, r, factor, o));
}

Result<Motion> TimeArcLengthScale(const Motion& m, TimeRange r, double factor,
                                  const EditOptions& o) {
  return WithGraph(m, TimeArcLengthScaleGraph(m.graph(), {m.path().Length(), "mm"}, r, factor, o));
}

Result<MotionGraph> DisplaceSampled(const MotionGraph& graph, const PiecewiseBezier1& f,
                                    double scale, TimeRange r, const FrameTimes& frames) {
  std::vector<double> t, s;
  MotionGraph::Cursor cursor;
  for (int64_t i = 0; i < frames.count; ++i) {
    const double ti = frames.Time(i);
    if (ti < graph.StartTime() || ti > graph.EndTime()) continue;
    double v = graph.Distance(ti, &cursor);
    if (ti >= r.start_s && ti <= r.end_s) v += scale * f.Evaluate((ti - r.start_s) / r.Width());
    t.push_back(ti);
    s.push_back(v);
  }
  return MotionGraph::FromSamples(t, s);
}

}  // namespace mocap
