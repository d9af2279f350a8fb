// Direct manipulation (the paper's section 5), as library functions for an interactive
// viewer: a camera, the ray through a screen point, the closest point on the path to that
// ray (temporal translation: drag the object along its path), the drag in a plane parallel
// to the film plane (spatial translation), the velocity drag, range bars placed by the
// closest point with their Frenet frame, and a drag session that recomputes every update
// from its start state, so that a long drag never drifts.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>

#include "mocap/motion/motion.h"
#include "mocap/scene/camera.h"
#include "mocap/status.h"

namespace mocap {

// The path parameter whose point is closest to the ray (a search over every segment).
CurveParameter ClosestPathParameterToRay(const MotionPath& path, const Ray& ray);

// Temporal translation by mouse: the distance along the path from the object at time t to
// the path's point under the mouse (delta_mm for TemporalTranslate).
double TemporalDragDelta(const Motion& motion, double t, const Camera& camera,
                         const Eigen::Vector2d& mouse_px);

// Spatial translation by mouse: the move from q to where the ray through the mouse meets
// the plane through q parallel to the film plane (delta_mm for SpatialTranslate).
Eigen::Vector3d FilmPlaneDrag(const Camera& camera, const Eigen::Vector3d& q,
                              const Eigen::Vector2d& mouse_px);

// Velocity drag: a tick mark dragged by delta_s along the path, over one frame interval,
// changes the speed by delta_s / (t_{i+1} - t_i).
double VelocityDragDelta(double delta_s_mm, double frame_interval_s);

// A range bar (green at the start of the range, red at its end): where it sits on the path,
// at which time the object passes there, and the Frenet frame of Q there (the bar lies
// along the normal). On a straight stretch the normal is the one nearest the camera's up.
struct RangeBar {
  double time_s = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d tangent = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero(),
                  binormal = Eigen::Vector3d::Zero();
};
RangeBar PlaceRangeBar(const Motion& motion, const Camera& camera, const Eigen::Vector2d& mouse_px);

// A drag: starts from a motion, takes a stream of parameter values (mm, mm/s, a factor:
// whatever `apply` takes), and recomputes each update from the start state. Commit keeps
// the last update, Cancel the start.
class DragSession {
 public:
  using Apply = std::function<Result<Motion>(const Motion& start, double value)>;
  DragSession(Motion start, Apply apply) : start_(std::move(start)), apply_(std::move(apply)) {}
  // The motion for this value; an error (and the previous state kept) if the edit refuses it.
  Result<Motion> Update(double value);
  const Motion& Current() const { return current_ ? *current_ : start_; }
  Motion Commit() const { return Current(); }
  Motion Cancel() const { return start_; }

 private:
  Motion start_;
  Apply apply_;
  std::optional<Motion> current_;
};

}  // namespace mocap
