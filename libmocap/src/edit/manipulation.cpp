#include "mocap/edit/manipulation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "mocap/edit/time_warp.h"

namespace mocap {
namespace {

// Squared distance from p to the ray's line (points behind the eye count too; a viewer
// only asks about what it shows).
double LineDistance2(const Ray& ray, const Eigen::Vector3d& p) {
  const Eigen::Vector3d v = p - ray.origin;
  return (v - v.dot(ray.direction) * ray.direction).squaredNorm();
}

}  // namespace

CurveParameter ClosestPathParameterToRay(const MotionPath& path, const Ray& ray) {
  const PiecewiseBezier3& q = path.curve();
  CurveParameter best{0, 0.0};
  double best_d = std::numeric_limits<double>::infinity();
  constexpr int kSamples = 16;
  for (int k = 0; k < q.SegmentCount(); ++k) {
    const Bezier3& b = q.segment(k);
    for (int i = 0; i <= kSamples; ++i) {
      const double d = LineDistance2(ray, b.Evaluate(static_cast<double>(i) / kSamples));
      if (d < best_d) best_d = d, best = CurveParameter{k, static_cast<double>(i) / kSamples};
    }
  }
  // Golden-section refinement around the best sample of its segment.
  const Bezier3& b = q.segment(best.segment);
  double lo = std::max(0.0, best.t - 1.0 / kSamples), hi = std::min(1.0, best.t + 1.0 / kSamples);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = LineDistance2(ray, b.Evaluate(x1)), f2 = LineDistance2(ray, b.Evaluate(x2));
  for (int i = 0; i < 100 && hi - lo > 1e-14; ++i) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = LineDistance2(ray, b.Evaluate(x1));
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = LineDistance2(ray, b.Evaluate(x2));
    }
  }
  best.t = 0.5 * (lo + hi);
  return best;
}

double TemporalDragDelta(const Motion& m, double t, const Camera& camera,
                         const Eigen::Vector2d& mouse) {
  const CurveParameter u = ClosestPathParameterToRay(m.path(), camera.RayThrough(mouse));
  return m.path().arc_length().Length(u) - m.graph().Distance(t);
}

Eigen::Vector3d FilmPlaneDrag(const Camera& camera, const Eigen::Vector3d& q,
                              const Eigen::Vector2d& mouse) {
  const Ray ray = camera.RayThrough(mouse);
  const Eigen::Vector3d n = camera.Forward();
  const double along = (q - ray.origin).dot(n) / ray.direction.dot(n);
  return ray.origin + along * ray.direction - q;
}

double VelocityDragDelta(double delta_s_mm, double frame_interval_s) {
  return delta_s_mm / frame_interval_s;
}

RangeBar PlaceRangeBar(const Motion& m, const Camera& camera, const Eigen::Vector2d& mouse) {
  const CurveParameter u = ClosestPathParameterToRay(m.path(), camera.RayThrough(mouse));
  const double s = m.path().arc_length().Length(u);
  RangeBar bar;
  bar.time_s =
      InverseDistance(m.graph(), s, m.StartTime(), m.EndTime());  // the first time it is there
  bar.position = m.path().Position(u);
  const Bezier3& seg = m.path().curve().segment(u.segment);
  const Eigen::Vector3d d1 = seg.Derivative(u.t), d2 = seg.SecondDerivative(u.t);
  bar.tangent = m.path().UnitTangent(u);
  Eigen::Vector3d b = d1.cross(d2);
  if (b.norm() <= 1e-12 * std::max(1.0, d1.squaredNorm())) {
    // Straight here: the normal nearest the camera's up.
    Eigen::Vector3d n = camera.up - camera.up.dot(bar.tangent) * bar.tangent;
    if (n.norm() < 1e-12) n = bar.tangent.unitOrthogonal();
    bar.normal = n.normalized();
    bar.binormal = bar.tangent.cross(bar.normal);
  } else {
    bar.binormal = b.normalized();
    bar.normal = bar.binormal.cross(bar.tangent);
  }
  return bar;
}

Result<Motion> DragSession::Update(double value) {
  Result<Motion> next = apply_(start_, value);
  if (next.ok()) current_ = *next;
  return next;
}

}  // namespace mocap
