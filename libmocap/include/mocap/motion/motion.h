// A motion: the path Q with the graph S. Position P(t) = Q(A⁻¹(S(t))) (the paper's section
// 3); velocity P'(t) = T(u) S'(t) with T the unit tangent. Lengths in mm, times in s.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "mocap/motion/motion_graph.h"
#include "mocap/motion/motion_path.h"
#include "mocap/status.h"

namespace mocap {

class Motion {
 public:
  // State for sequential evaluation (non-decreasing times): O(1) lookups in S and A⁻¹.
  struct Cursor {
    MotionGraph::Cursor graph;
    ArcLength::Cursor arc_length;
  };

  Motion() = default;
  // Fails unless S stays within [0, L] (to a relative 1e-9 of L, then clamped).
  static Result<Motion> Create(MotionPath path, MotionGraph graph);
  // The same with a path shared (paths never change once built): motions that differ only
  // in timing, such as the states of an edit, share one path and its arc-length tables.
  static Result<Motion> Create(std::shared_ptr<const MotionPath> path, MotionGraph graph);

  const MotionPath& path() const { return *path_; }
  const std::shared_ptr<const MotionPath>& shared_path() const { return path_; }
  const MotionGraph& graph() const { return graph_; }
  double StartTime() const { return graph_.StartTime(); }
  double EndTime() const { return graph_.EndTime(); }

  // P(t), t clamped to [StartTime(), EndTime()]. Exact A⁻¹ (Newton).
  Eigen::Vector3d Position(double t) const;
  // P(t) with the certified table inverse (error <= the path's fast_inverse_tolerance_mm)
  // and the cursor's O(1) lookups: the resampling path.
  Eigen::Vector3d Position(double t, Cursor* cursor) const;
  // P'(t) in mm/s.
  Eigen::Vector3d Velocity(double t) const;
  // The path parameter at time t: A⁻¹(S(t)).
  CurveParameter PathParameter(double t) const;

 private:
  Motion(std::shared_ptr<const MotionPath> path, MotionGraph graph)
      : path_(std::move(path)), graph_(std::move(graph)) {}
  std::shared_ptr<const MotionPath> path_ = std::make_shared<const MotionPath>();
  MotionGraph graph_;
};

}  // namespace mocap
