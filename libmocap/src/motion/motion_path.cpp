#include "mocap/motion/motion_path.h"

namespace mocap {

Eigen::Vector3d MotionPath::UnitTangent(CurveParameter p) const {
  const Bezier3& segment = curve().segment(p.segment);
  const Eigen::Vector3d d1 = segment.Derivative(p.t);
  const double n1 = d1.norm();
  // Relative to the segment's size, so that rounding noise is not taken for a direction.
  const double scale = (segment.b[3] - segment.b[0]).norm() + (segment.b[1] - segment.b[0]).norm() +
                       (segment.b[2] - segment.b[3]).norm();
  if (n1 > 1e-12 * scale) return d1 / n1;
  const Eigen::Vector3d d2 = segment.SecondDerivative(p.t);
  const double n2 = d2.norm();
  if (n2 > 1e-12 * scale) return d2 / n2;
  return Eigen::Vector3d::Zero();
}

}  // namespace mocap
