// The paper's spatial tools (section 4.2): moving the object at a time by a 3D vector by
// displacing the path Q, with the falloff in time converted to the path's parameter, and
// then S adjusted to keep either the duration of the range or its speed; and `reach`, the
// animator's goal "be at this point at this time".
#pragma once

#include <Eigen/Core>

#include "mocap/edit/graph_edit.h"

namespace mocap {

// How S follows a changed path (the paper's section 4.2, last paragraph).
enum class Keep {
  kDuration,  // arc-length scale (4.3.2): the range lasts as long as before
  kVelocity,  // time/arc-length scale (4.3.1): the range lasts longer as the path does
};

// Q~(u) = Q(u) + delta k F~(u) over the parameters [u_alpha, u_beta] the object passes in
// the range: F~ is the positional displacement function of time carried to u (sampled at
// 13 evenly spaced times of the range and at t, and interpolated by the smoothest cubic
// with the continuity asked for at the ends), and k = 1 / F~(u_t). Then S follows:
// - keeping the duration, the object keeps its schedule along the path (at every time the
//   same parameter u, so P̄(t') = P(t') + delta k F~(u(t'))): S̄ = Ā(u(t')) at the falloff's
//   times and every 1/240 s, as a monotone Hermite through those values (C1 ends), or as S
//   plus a change that is C2 at the range's ends (C2 ends). The goal holds at t, and the
//   opposite move restores the motion (to about 3e-10 mm in the tests);
// - keeping the velocity, the range is scaled as the paper's 4.3.1 says and S nudged so
//   that the object is at its old position + delta at t; the opposite move (over the
//   lengthened range) brings the object back at t, not the whole motion.
// The range must see the object move along the path.
Result<Motion> SpatialTranslate(const Motion& motion, double t, const Eigen::Vector3d& delta_mm,
                                TimeRange range, Keep keep, const EditOptions& options = {});

// A spatial translation prepared for a drag: everything that depends only on the start
// motion, the range, t and the options (the checks, the falloff carried to u, the cut of S)
// is done once, so that each update only scales the falloff by its delta, adds it to Q,
// rebuilds the displaced stretch's arc-length tables and S over the range. Apply(delta)
// gives exactly what SpatialTranslate(motion, t, delta, ...) gives; the motion passed to
// Prepare must outlive the preparation.
class SpatialTranslation {
 public:
  SpatialTranslation() = default;  // unprepared: Apply() refuses
  static Result<SpatialTranslation> Prepare(const Motion& motion, double t, TimeRange range,
                                            Keep keep, const EditOptions& options = {});
  Result<Motion> Apply(const Eigen::Vector3d& delta_mm) const;

 private:
  const Motion* motion_ = nullptr;
  double t_ = 0.0;
  TimeRange range_;
  Keep keep_ = Keep::kDuration;
  EditOptions options_;
  PiecewiseBezier1 falloff_;  // F~ over [u_alpha, u_beta], scaled by k so that it is 1 at u_t
  double u_t_ = 0.0;
};

struct ReachOptions {
  EditOptions edit;
  // A target within this distance (mm) of the path is reached by temporal translation to
  // its closest point; a target further away by spatial translation.
  double on_path_mm = 1e-3;

  // Ok, or kInvalidArgument: the edit's options (EditOptions::Validate), on_path_mm finite
  // and >= 0.
  Status Validate() const;
};

// Be at `target_mm` at time t: temporal translation when the target is on the path,
// spatial translation (keeping `keep`) otherwise.
Result<Motion> Reach(const Motion& motion, double t, const Eigen::Vector3d& target_mm,
                     TimeRange range, Keep keep, const ReachOptions& options = {});

// The closest point on the path to p (a global search over every segment).
CurveParameter ClosestPathParameter(const MotionPath& path, const Eigen::Vector3d& p);

// True when p lies within tolerance_mm of the path: where `reach` moves in time only.
bool IsOnPath(const MotionPath& path, const Eigen::Vector3d& p, double tolerance_mm);

}  // namespace mocap
