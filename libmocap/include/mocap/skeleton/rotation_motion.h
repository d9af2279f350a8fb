// A rotation motion: a joint's orientation over time as the rotation path Q on S³ with a
// motion graph S(t) of angle (degrees) against time (s), exactly as a marker's motion is its
// path with a graph of distance (motion/motion.h). Orientation R(t) = Q(A⁻¹(S(t))); angular
// velocity ω(t) = axis(u) S'(t), the world-frame turning axis of the path times the angular
// speed in degrees per second. So the paper's timing tools (edit/graph_edit.h) apply to S
// unchanged: a rotation is tick marks along a path on the sphere (the paper's section 9).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>

#include "mocap/motion/motion_graph.h"
#include "mocap/skeleton/rotation_path.h"
#include "mocap/status.h"

namespace mocap {

class RotationMotion {
 public:
  RotationMotion() = default;
  // Fails unless S stays within [0, L] degrees (to a relative 1e-9 of L, then clamped).
  static Result<RotationMotion> Create(RotationPath path, MotionGraph angle_graph_deg);
  // The same with a path shared: motions that differ only in timing share one path.
  static Result<RotationMotion> Create(std::shared_ptr<const RotationPath> path,
                                       MotionGraph angle_graph_deg);

  const RotationPath& path() const { return *path_; }
  const std::shared_ptr<const RotationPath>& shared_path() const { return path_; }
  // S(t): degrees turned along the path by time t (s).
  const MotionGraph& graph() const { return graph_; }
  double StartTime() const { return graph_.StartTime(); }
  double EndTime() const { return graph_.EndTime(); }

  // R(t), t clamped to [StartTime(), EndTime()].
  Eigen::Quaterniond Orientation(double t) const;
  // ω(t) in the world frame, degrees per second (the axis times the speed S'(t)).
  Eigen::Vector3d AngularVelocityDegPerS(double t) const;
  // The path parameter at time t: A⁻¹(S(t)).
  CurveParameter PathParameter(double t) const;

 private:
  RotationMotion(std::shared_ptr<const RotationPath> path, MotionGraph graph)
      : path_(std::move(path)), graph_(std::move(graph)) {}
  std::shared_ptr<const RotationPath> path_ = std::make_shared<const RotationPath>();
  MotionGraph graph_;
};

}  // namespace mocap
