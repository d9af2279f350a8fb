// The paper's timing tools (sections 4.1, 4.3 and 4.4) on a rotation motion: the same
// functions on S as for a marker (graph_edit.h's *Graph functions, with the path's angle in
// degrees as its length), the rotation path kept and shared. Temporal translation by
// delta_deg turns the orientation at t delta_deg further along its path; velocities are in
// degrees per second. Refusals name the interval the parameter may take, as for markers.
#pragma once

#include "mocap/edit/graph_edit.h"
#include "mocap/motion/time_range.h"
#include "mocap/skeleton/rotation_motion.h"
#include "mocap/status.h"

namespace mocap {

Result<RotationMotion> TemporalTranslate(const RotationMotion& motion, double t, double delta_deg,
                                         TimeRange range, const EditOptions& options = {});
Result<RotationMotion> ChangeVelocity(const RotationMotion& motion, double t,
                                      double delta_deg_per_s, TimeRange range,
                                      const EditOptions& options = {});
Result<RotationMotion> TimeScale(const RotationMotion& motion, TimeRange range, double factor,
                                 const EditOptions& options = {});
Result<RotationMotion> ArcLengthScale(const RotationMotion& motion, TimeRange range, double factor,
                                      const EditOptions& options = {});
Result<RotationMotion> TimeArcLengthScale(const RotationMotion& motion, TimeRange range,
                                          double factor, const EditOptions& options = {});

}  // namespace mocap
