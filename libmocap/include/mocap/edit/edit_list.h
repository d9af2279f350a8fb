// Edits as data: one struct per edit of an edit list (docs/edit-list.md documents its JSON form),
// applied in order to the fitted motions of a take's markers. Edits are stored, not baked:
// the fit plus the list gives the result, so undo is dropping the last edit and a refit can
// take the same list.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocap/edit/graph_edit.h"
#include "mocap/edit/path_edit.h"
#include "mocap/edit/time_warp.h"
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
  kRemoveSamples,       // frames [frame_first, frame_last] of the named markers; needs the
                        // take (ApplyTakeEdit in document/remove_samples.h), not ApplyEdit
  kRotate,              // axis, angle_deg at time_s on one joint of a skeleton; needs the
                        // skeleton (edit/skeleton_edit.h), not ApplyEdit
};

// The edit list's name of an op ("temporal_translate", ...), and back (nothing for a name
// that is not an op); EditOpNames lists them all, comma-separated, in the enum's order.
const char* EditOpName(EditOp op);
std::optional<EditOp> EditOpFromName(std::string_view name);
std::string EditOpNames();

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
  // remove_samples: the frames, inclusive, in the file's numbering (Take::frame_number_base
  // is the number of the frame at time 0).
  int64_t frame_first = 0;
  int64_t frame_last = -1;
  // spatial_translate and reach on one joint of a skeleton (inverse kinematics,
  // edit/skeleton_edit.h): the top joint of the chain whose rotations are solved; empty:
  // the default (DefaultChainRoot in skeleton/inverse_kinematics.h). Marker edits ignore it.
  std::string chain_root;
  // rotate: the turn at time_s, about `axis` (a unit vector in the joint's parent's axes) by
  // angle_deg degrees (right-handed).
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  double angle_deg = 0.0;
  EditOptions options;
};

// A marker's fitted motions: one per piece (pieces are separated by long gaps), in time order.
struct MarkerMotions {
  std::string name;
  std::vector<Motion> pieces;
};

// Applies one edit to the markers it names (all when it names none). A remove_samples edit
// is refused here: it refits from the take's frames (ApplyTakeEdit does it); so is a rotate,
// which turns a skeleton's joint (edit/skeleton_edit.h), not a marker's motion.
//
// A timing edit (temporal translation, velocity, time scale, or a reach to a point on the
// path) is one warp of the take's clock, given to every named marker (time_warp.h), so a
// rigid body stays rigid at every frame. The warp is that of the edit on the reference: the
// first named marker with a piece whose time span holds the whole range, which gets the
// edit itself. Every piece of every named marker is warped by it, including pieces that
// hold only a part of the range (a marker with a gap there): a piece before the range is
// kept, one after it moves by the change of duration, and one over a part of it is warped
// there, starting and ending at the warped times of its own ends, so its gaps move and
// stretch with the clock. With no named marker over the whole range, a time scale's warp is
// the clock's own time scale (TimeWarp::FromTimeScale), provided that the range lies within
// the named markers' motion; a temporal translation or velocity fails, naming the edit and
// the range, since it is defined by where a marker is along its path. A marker with no
// pieces at all has nothing to warp. Nothing is changed unless every piece can be warped.
//
// A spatial edit edits, on each marker, the piece whose time span holds the range: a
// spatial move or reach moves every named marker by the first one's move, as a rigid body;
// the other scales change distances, so each marker gets its own. Later pieces follow each
// marker's change of duration. A named marker with no piece over the range fails the edit,
// saying why (outside its motion, past an end, or a gap); with "all", such a marker is left
// as it is, with a warning.
//
// `duration_change_s`, when given, receives how much later than before the edited range
// now ends (0 for edits that keep the duration): the take's end moves by as much.
//
// `clock`, when given, receives the warp of the take's clock (new time -> old time) that a
// timing edit applied, built even where no piece needed it, and nothing for a spatial edit:
// what a format with one clock for every channel (BVH) needs to retime its other data
// (edit/clock_map.h composes a list's warps).
Status ApplyEdit(const Edit& edit, double rate_hz, std::vector<MarkerMotions>* markers,
                 std::vector<std::string>* warnings, double* duration_change_s = nullptr,
                 std::optional<TimeWarp>* clock = nullptr);

}  // namespace mocap
