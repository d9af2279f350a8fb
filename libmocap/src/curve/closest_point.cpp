#include "mocap/curve/closest_point.h"

namespace mocap {

double ProjectOnCubic(const PowerCubic& b, const Eigen::Vector3d& p, double u, double* distance2) {
  Eigen::Vector3d q = b.Evaluate(u);
  double best = (q - p).squaredNorm();
  for (int iter = 0; iter < 8; ++iter) {
    // The Newton step of NewtonStep, reusing the point already evaluated at u.
    const Eigen::Vector3d d = q - p;
    const Eigen::Vector3d d1 = b.c1 + u * (2.0 * b.c2 + 3.0 * u * b.c3);
    const Eigen::Vector3d d2 = 2.0 * b.c2 + 6.0 * u * b.c3;
    const double num = d.dot(d1), den = d1.dot(d1) + d.dot(d2);
    if (!(std::abs(den) > 0)) break;
    const double next = std::clamp(u - num / den, 0.0, 1.0);
    const Eigen::Vector3d qn = b.Evaluate(next);
    const double dn = (qn - p).squaredNorm();
    if (!(dn < best)) break;
    const bool converged = std::abs(next - u) < 1e-9;
    best = dn;
    u = next;
    q = qn;
    if (converged) break;  // Newton's next step would move by ~1e-18
  }
  if (distance2 != nullptr) *distance2 = best;
  return u;
}

double ControlBoxDistance2(const Bezier3& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d lo = b.b[0].cwiseMin(b.b[1]).cwiseMin(b.b[2]).cwiseMin(b.b[3]);
  const Eigen::Vector3d hi = b.b[0].cwiseMax(b.b[1]).cwiseMax(b.b[2]).cwiseMax(b.b[3]);
  return (p.cwiseMax(lo).cwiseMin(hi) - p).squaredNorm();
}

}  // namespace mocap
