#include "mocap/skeleton/rotation_motion.h"

#include <algorithm>
#include <string>

#include "internal/number_text.h"

namespace mocap {

Result<RotationMotion> RotationMotion::Create(RotationPath path, MotionGraph graph) {
  return Create(std::make_shared<const RotationPath>(std::move(path)), std::move(graph));
}

Result<RotationMotion> RotationMotion::Create(std::shared_ptr<const RotationPath> path,
                                              MotionGraph graph) {
  if (path == nullptr || path->empty() || graph.empty())
    return Status(ErrorCode::kInvalidArgument, "a rotation motion needs a path and a graph");
  const double length = path->LengthDeg();
  const double tolerance = 1e-9 * std::max(length, 1.0);
  // S never decreases, so its extremes are at the ends.
  const double s_first = graph.curve().segment(0).b[0];
  const double s_last = graph.curve().segments().back().b[3];
  if (s_first < -tolerance || s_last > length + tolerance) {
    return Status(ErrorCode::kInconsistent,
                  "rotation graph runs over [" + internal::NumberText(s_first) + ", " +
                      internal::NumberText(s_last) + "] degrees but the path turns " +
                      internal::NumberText(length) + " degrees");
  }
  return RotationMotion(std::move(path), std::move(graph));
}

CurveParameter RotationMotion::PathParameter(double t) const {
  return path_->Inverse(graph_.Distance(t));
}

Eigen::Quaterniond RotationMotion::Orientation(double t) const {
  return path_->Orientation(PathParameter(t));
}

Eigen::Vector3d RotationMotion::AngularVelocityDegPerS(double t) const {
  const double v = graph_.Velocity(t);
  if (v == 0.0) return Eigen::Vector3d::Zero();
  return path_->TurnAxis(PathParameter(t)) * v;
}

}  // namespace mocap
