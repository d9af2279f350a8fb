#include "range_bars.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace mocap::view {
namespace {

// The segment of 3D direction `d` (unit) centred on p, `length_mm` long, as it projects;
// false when an end is behind the camera.
bool Projected(const Camera& c, const Eigen::Vector3d& p, const Eigen::Vector3d& d,
               double length_mm, Eigen::Vector2d* a, Eigen::Vector2d* b) {
  const Eigen::Vector3d pa = p - 0.5 * length_mm * d, pb = p + 0.5 * length_mm * d;
  if ((pa - c.eye).dot(c.Forward()) <= 0.0 || (pb - c.eye).dot(c.Forward()) <= 0.0) return false;
  *a = c.Project(pa), *b = c.Project(pb);
  return a->allFinite() && b->allFinite();
}

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

const char* BarOrientationName(BarOrientation o) {
  switch (o) {
    case BarOrientation::kNormal:
      return "normal";
    case BarOrientation::kBinormal:
      return "binormal";
    case BarOrientation::kAcrossOnScreen:
      return "screen";
  }
  return "?";
}

bool RangeBarAt(const Motion& piece, double t, const Camera& c, RangeBar* bar,
                const RangeBarOptions& o) {
  const Eigen::Vector3d p = piece.Position(t);
  const double depth = (p - c.eye).dot(c.Forward());
  if (!p.allFinite() || depth <= 0.0) return false;
  const Eigen::Vector2d centre = c.Project(p);
  if (!centre.allFinite()) return false;
  const double length_mm = o.length_px * depth / c.FocalPx();
  // Q's Frenet frame at the path parameter of t: T from Q', N from the part of Q'' across T.
  // The direction of motion there, on screen (zero where it points at the camera).
  Eigen::Vector3d v = piece.Velocity(t);
  if (!(v.norm() > 1e-9)) {
    const double dt = 1e-3 * std::max(1e-3, piece.EndTime() - piece.StartTime());
    v = piece.Position(std::min(piece.EndTime(), t + dt)) -
        piece.Position(std::max(piece.StartTime(), t - dt));
  }
  Eigen::Vector2d path_dir = Eigen::Vector2d::Zero(), a, b;
  if (v.norm() > 0.0 && Projected(c, p, v.normalized(), 1e-3 * length_mm, &a, &b) &&
      (b - a).norm() > 1e-12)
    path_dir = (b - a).normalized();
  const double min_sin = std::sin(o.min_angle_to_path_deg * M_PI / 180.0);
  const CurveParameter u = piece.PathParameter(t);
  const Bezier3& seg = piece.path().curve().segment(u.segment);
  const Eigen::Vector3d d1 = seg.Derivative(u.t), d2 = seg.SecondDerivative(u.t);
  const double speed = d1.norm();
  if (speed > 0.0) {
    const Eigen::Vector3d tangent = d1 / speed;
    const Eigen::Vector3d across = d2 - d2.dot(tangent) * tangent;
    const double curvature = across.norm() / (speed * speed);  // |Q' x Q''| / |Q'|^3
    if (curvature >= o.min_curvature_per_mm) {
      const Eigen::Vector3d normal = across.normalized(), binormal = tangent.cross(normal);
      const std::pair<Eigen::Vector3d, BarOrientation> tries[] = {
          {normal, BarOrientation::kNormal}, {binormal, BarOrientation::kBinormal}};
      for (const auto& [d, orientation] : tries) {
        if (Projected(c, p, d, length_mm, &a, &b) &&
            (b - a).norm() >= o.min_screen_fraction * o.length_px &&
            std::abs(Cross2((b - a).normalized(), path_dir)) >= min_sin) {
          // Centred on P's own pixel (a projection is not affine along the bar).
          const Eigen::Vector2d shift = centre - 0.5 * (a + b);
          *bar = RangeBar{a + shift, b + shift, orientation};
          return true;
        }
      }
    }
  }
  // Across the path on screen: perpendicular to where the motion goes there.
  if (path_dir.isZero()) return false;  // the motion points at the camera: no direction
  const Eigen::Vector2d n(-path_dir.y(), path_dir.x());
  *bar = RangeBar{centre - 0.5 * o.length_px * n, centre + 0.5 * o.length_px * n,
                  BarOrientation::kAcrossOnScreen};
  return true;
}

}  // namespace mocap::view
