#include "mocap/motion/motion.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "internal/number_text.h"

namespace mocap {

Result<Motion> Motion::Create(MotionPath path, MotionGraph graph) {
  return Create(std::make_shared<const MotionPath>(std::move(path)), std::move(graph));
}

Result<Motion> Motion::Create(std::shared_ptr<const MotionPath> path, MotionGraph graph) {
  if (path == nullptr || path->empty() || graph.empty())
    return Status(ErrorCode::kInvalidArgument, "a motion needs a path and a graph");
  const double length = path->Length();
  const double tolerance = 1e-9 * std::max(length, 1.0);
  // S never decreases, so its extremes are at the ends.
  const double s_first = graph.curve().segment(0).b[0];
  const double s_last = graph.curve().segments().back().b[3];
  if (s_first < -tolerance || s_last > length + tolerance) {
    return Status(ErrorCode::kInconsistent,
                  "motion graph runs over [" + internal::NumberText(s_first) + ", " +
                      internal::NumberText(s_last) + "] mm but the path is " +
                      internal::NumberText(length) + " mm long");
  }
  return Motion(std::move(path), std::move(graph));
}

CurveParameter Motion::PathParameter(double t) const {
  return path_->arc_length().Inverse(graph_.Distance(t));
}

Eigen::Vector3d Motion::Position(double t) const { return path_->Position(PathParameter(t)); }

Eigen::Vector3d Motion::Position(double t, Cursor* cursor) const {
  const double s = graph_.Distance(t, &cursor->graph);
  return path_->Position(path_->arc_length().InverseFast(s, &cursor->arc_length));
}

Eigen::Vector3d Motion::Velocity(double t) const {
  const double v = graph_.Velocity(t);
  if (v == 0.0) return Eigen::Vector3d::Zero();
  return path_->UnitTangent(PathParameter(t)) * v;
}

}  // namespace mocap
