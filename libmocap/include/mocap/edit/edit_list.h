// Edits as data: one struct per edit of an edit list (the README documents its JSON form),
// applied in order to the fitted motions of a take's markers. Edits are stored, not baked:
// the fit plus the list gives the result, so undo is dropping the last edit and a refit can
// take the same list.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mocap/edit/graph_edit.h"
#include "mocap/edit/path_edit.h"
#include "mocap/motion/motion.h"

namespace mocap {

enum class EditOp {
  kTemporalTranslate,   // delta_mm along the path at time_s
  kSpatialTranslate,    // vector_mm (the move) at time_s, keep
  kReach,               // vector_mm (the target) at time_s, keep
  kTimeScale,           // factor, or duration_s for the range
  kArcLengthScale,      // factor
  kTimeArcLengthScale,  // factor
  kVelocity,            // delta_mm_per_s at time_s
};

const char* EditOpName(EditOp op);

struct Edit {
  EditOp op = EditOp::kTemporalTranslate;
  std::vector<std::string> markers;  // empty: every marker
  double time_s = std::numeric_limits<double>::quiet_NaN();
  TimeRange range;
  double delta_mm = 0.0;
  Eigen::Vector3d vector_mm = Eigen::Vector3d::Zero();
  Keep keep = Keep::kDuration;
  double factor = std::numeric_limits<double>::quiet_NaN();
  double duration_s = std::numeric_limits<double>::quiet_NaN();
  double delta_mm_per_s = 0.0;
  EditOptions options;
};

// A marker's fitted motions: one per piece (pieces are separated by long gaps), in time order.
struct MarkerMotions {
  std::string name;
  std::vector<Motion> pieces;
};

// Applies one edit to the markers it names (all when it names none). On each marker it
// edits the piece whose time span holds the range. Timing edits (temporal translation,
// velocity, time scale) on several markers are computed on the first of them and given to
// the others as the same time warp (time_warp.h), so they stay in sync; a spatial move or
// reach moves every named marker by the first one's move, as a rigid body. The other
// scales change distances, so each marker gets its own. Every marker's later pieces follow
// a change of duration. Markers named "all" that have no piece over the range are left as
// they are, with a warning. `duration_change_s`, when given, receives how much later than
// before the first edited marker now leaves the range (0 for edits that keep the duration):
// the take's end moves by as much.
Status ApplyEdit(const Edit& edit, double rate_hz, std::vector<MarkerMotions>* markers,
                 std::vector<std::string>* warnings, double* duration_change_s = nullptr);

}  // namespace mocap
