#include "mocap/motion/motion_graph.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "internal/number_text.h"

namespace mocap {

bool IsNonDecreasing(const Bezier1& segment) {
  const double d0 = segment.b[1] - segment.b[0];
  const double d1 = segment.b[2] - segment.b[1];
  const double d2 = segment.b[3] - segment.b[2];
  if (!(d0 >= 0.0 && d2 >= 0.0)) return false;
  return d1 >= 0.0 || d1 * d1 <= d0 * d2;
}

namespace {

// Moves a segment that decreases by rounding only onto non-decreasing control points: it
// is blended with the straight segment between its ends (whose control points rise evenly)
// by the least weight, doubled from 1e-16, that makes it pass the exact test. Non-decreasing
// cubics with those ends form a convex set holding the straight one, so a small enough
// weight is found unless the ends themselves decrease. The ends stay; true when no
// control point moved by more than `tolerance`.
bool RepairRounding(Bezier1* s, double tolerance) {
  const double rise = s->b[3] - s->b[0];
  if (!(rise >= 0.0)) return false;
  const double line[4] = {s->b[0], s->b[0] + rise / 3.0, s->b[3] - rise / 3.0, s->b[3]};
  for (double weight = 1e-16; weight <= 1.0; weight *= 2.0) {
    Bezier1 r = *s;
    double moved = 0.0;
    for (int i = 1; i <= 2; ++i) {
      const size_t k = static_cast<size_t>(i);
      r.b[k] = s->b[k] + weight * (line[i] - s->b[k]);
      moved = std::max(moved, std::abs(r.b[k] - s->b[k]));
    }
    if (moved > tolerance) return false;
    if (IsNonDecreasing(r)) {
      *s = r;
      return true;
    }
  }
  return false;
}

}  // namespace

Result<MotionGraph> MotionGraph::FromCurve(PiecewiseBezier1 curve) {
  if (curve.empty()) return Status(ErrorCode::kInvalidArgument, "a motion graph needs a segment");
  for (int i = 0; i < curve.SegmentCount(); ++i) {
    const Bezier1& s = curve.segment(i);
    for (double b : s.b) {
      if (!std::isfinite(b)) {
        return Status(ErrorCode::kInvalidArgument, "motion graph segment " + std::to_string(i) +
                                                       " has a non-finite control point");
      }
    }
    if (!IsNonDecreasing(s)) {
      const double scale = std::max({std::abs(s.b[0]), std::abs(s.b[3]), 1.0});
      Bezier1 repaired = s;
      if (RepairRounding(&repaired, 1e-12 * scale)) {
        curve.mutable_segment(i) = repaired;
        continue;
      }
      return Status(ErrorCode::kInvalidArgument,
                    "motion graph segment " + std::to_string(i) + " (t in [" +
                        std::to_string(curve.knots()[static_cast<size_t>(i)]) + ", " +
                        std::to_string(curve.knots()[static_cast<size_t>(i) + 1]) +
                        "] s) decreases: the object would run backwards");
    }
  }
  return MotionGraph(std::move(curve));
}

Result<MotionGraph> MotionGraph::FromSamples(const std::vector<double>& t,
                                             const std::vector<double>& s) {
  const size_t n = t.size();
  if (n < 2 || s.size() != n) {
    return Status(ErrorCode::kInvalidArgument,
                  "a motion graph needs at least two samples and one distance per time (got " +
                      std::to_string(n) + " times, " + std::to_string(s.size()) + " distances)");
  }
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s[i]))
      return Status(ErrorCode::kInvalidArgument,
                    "distance sample " + std::to_string(i) + " is not finite");
    if (i > 0 && s[i] < s[i - 1]) {
      return Status(ErrorCode::kInvalidArgument,
                    "distance samples decrease at sample " + std::to_string(i) + " (" +
                        internal::NumberText(s[i - 1]) + " -> " + internal::NumberText(s[i]) +
                        " mm): the object would run backwards");
    }
  }
  const Status knots_ok = PiecewiseBezier1::Validate(t, n - 1);
  if (!knots_ok.ok()) return Status(knots_ok.code(), "sample times: " + knots_ok.message());

  // Slopes of the intervals, then tangents: zero at a local flat, else the mean of the two
  // neighbouring slopes (one-sided at the ends).
  std::vector<double> slope(n - 1), m(n);
  for (size_t i = 0; i + 1 < n; ++i) slope[i] = (s[i + 1] - s[i]) / (t[i + 1] - t[i]);
  m[0] = slope[0];
  m[n - 1] = slope[n - 2];
  for (size_t i = 1; i + 1 < n; ++i) {
    m[i] = (slope[i - 1] == 0.0 || slope[i] == 0.0) ? 0.0 : 0.5 * (slope[i - 1] + slope[i]);
  }
  // Limit the tangents so that alpha + beta <= 3 on every interval; lowering a tangent only
  // helps the neighbouring interval, so one pass suffices.
  for (size_t i = 0; i + 1 < n; ++i) {
    if (slope[i] == 0.0) {
      m[i] = m[i + 1] = 0.0;
      continue;
    }
    const double alpha = m[i] / slope[i], beta = m[i + 1] / slope[i];
    if (alpha + beta > 3.0) {
      const double tau = 3.0 / (alpha + beta);
      m[i] = tau * alpha * slope[i];
      m[i + 1] = tau * beta * slope[i];
    }
  }
  std::vector<Bezier1> segments(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    const double h = t[i + 1] - t[i];
    const double b1 = std::min(s[i] + m[i] * h / 3.0, s[i + 1]);
    const double b2 = std::max(s[i + 1] - m[i + 1] * h / 3.0, b1);
    segments[i] = Bezier1{{s[i], b1, b2, s[i + 1]}};
  }
  return FromCurve(PiecewiseBezier1(t, std::move(segments)));
}

Result<MotionGraph> MotionGraph::FromFrameSamples(double start_time_s, double rate_hz,
                                                  const std::vector<double>& s) {
  if (!(rate_hz > 0.0 && std::isfinite(rate_hz)))
    return Status(ErrorCode::kInvalidArgument, "frame rate must be positive");
  std::vector<double> t(s.size());
  for (size_t i = 0; i < t.size(); ++i) t[i] = start_time_s + static_cast<double>(i) / rate_hz;
  return FromSamples(t, s);
}

double MotionGraph::Distance(double t, Cursor* cursor) const {
  const int i = curve_.Locate(t, cursor->segment);
  cursor->segment = i;
  return curve_.segment(i).Evaluate(std::clamp(curve_.LocalParameter(i, t), 0.0, 1.0));
}

double MotionGraph::Velocity(double t) const {
  if (t < StartTime() || t > EndTime()) return 0.0;
  return curve_.Derivative(t);
}

double MotionGraph::Acceleration(double t) const {
  if (t < StartTime() || t > EndTime()) return 0.0;
  return curve_.SecondDerivative(t);
}

}  // namespace mocap
