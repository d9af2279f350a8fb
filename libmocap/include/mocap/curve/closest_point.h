// Closest points on cubic Bézier segments, and the forms that make them cheap: the cubic
// Bernstein basis, a cubic in power form (for evaluation with derivatives in inner loops),
// Newton towards the closest point from a starting parameter (keeping only steps that bring
// the curve closer), a box bound that tells when a segment cannot be closer, and an upper
// bound of a piece's length by its control polygon. Used by the fit (samples onto Q), the
// edits (a point onto the moved path) and the viewer (the path under the mouse).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>

#include "mocap/curve/bezier.h"

namespace mocap {

// The cubic Bernstein basis at u: (1 - u)^3, 3u(1 - u)^2, 3u^2(1 - u), u^3.
inline Eigen::Vector4d CubicBernstein(double u) {
  const double s = 1 - u;
  return Eigen::Vector4d(s * s * s, 3 * u * s * s, 3 * u * u * s, u * u * u);
}

// A cubic in power form, c0 + c1 u + c2 u^2 + c3 u^3: the cheapest to evaluate with its
// derivatives in the inner loops (the Bézier form stays the stored one).
struct PowerCubic {
  Eigen::Vector3d c0, c1, c2, c3;

  explicit PowerCubic(const Bezier3& b)
      : c0(b.b[0]),
        c1(3.0 * (b.b[1] - b.b[0])),
        c2(3.0 * (b.b[2] - 2.0 * b.b[1] + b.b[0])),
        c3(b.b[3] - 3.0 * b.b[2] + 3.0 * b.b[1] - b.b[0]) {}

  Eigen::Vector3d Evaluate(double u) const { return c0 + u * (c1 + u * (c2 + u * c3)); }
  Eigen::Vector3d Derivative(double u) const { return c1 + u * (2.0 * c2 + 3.0 * u * c3); }
};

// An upper bound of the length of the cubic between parameters u0 and u1 (either order):
// the length of the control polygon of that piece of it, whose control points are
// B(u0), B(u0) + h B'(u0) / 3, B(u1) - h B'(u1) / 3 and B(u1) with h = u1 - u0.
inline double PieceLengthBound(const PowerCubic& b, double u0, double u1) {
  if (u1 < u0) std::swap(u0, u1);
  const double h = u1 - u0;
  const Eigen::Vector3d p0 = b.Evaluate(u0), p3 = b.Evaluate(u1);
  const Eigen::Vector3d d0 = (h / 3.0) * b.Derivative(u0), d3 = (h / 3.0) * b.Derivative(u1);
  return d0.norm() + (p3 - d3 - p0 - d0).norm() + d3.norm();
}

// One Newton step of |B(u) - p|^2 towards a stationary point, clamped to [0, 1].
inline double NewtonStep(const PowerCubic& b, const Eigen::Vector3d& p, double u) {
  const Eigen::Vector3d d = b.Evaluate(u) - p;
  const Eigen::Vector3d d1 = b.c1 + u * (2.0 * b.c2 + 3.0 * u * b.c3);
  const Eigen::Vector3d d2 = 2.0 * b.c2 + 6.0 * u * b.c3;
  const double num = d.dot(d1), den = d1.dot(d1) + d.dot(d2);
  if (!(std::abs(den) > 0)) return u;
  return std::clamp(u - num / den, 0.0, 1.0);
}

// Newton towards the closest point of the segment to p from parameter u (at most 8 steps,
// each accepted only if it gets closer): a local minimum of the distance, the global one
// when u starts in its basin. `distance2` (if given) gets the squared distance there.
double ProjectOnCubic(const PowerCubic& b, const Eigen::Vector3d& p, double u,
                      double* distance2 = nullptr);

// Squared distance from p to the axis-aligned box around the control points (which holds
// the whole segment): no point of the segment is closer.
double ControlBoxDistance2(const Bezier3& b, const Eigen::Vector3d& p);

}  // namespace mocap
