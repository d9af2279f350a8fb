// An edit list written as BVH (`mocap edit IN.bvh ... -o OUT.bvh`). A BVH file stores
// rotations, not positions: its joints are placed by the rotations above them, and one clock
// runs every channel. So a timing edit (one warp of the take's clock, edit/clock_map.h) is
// written by retiming every channel (skeleton/retime.h: slerp of the rotations at the warped
// time), a spatial edit of the root's track as a translation of the whole skeleton, a
// spatial_translate or reach on one other joint by inverse kinematics of the chain above it
// and a rotate by turning the joint (edit/skeleton_edit.h); other spatial edits of joints
// are refused.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mocap/document/remove_samples.h"
#include "mocap/edit/clock_map.h"
#include "mocap/edit/edit_list.h"
#include "mocap/edit/skeleton_edit.h"
#include "mocap/take/take.h"

namespace mocap::tool {

// How one edit of the list was applied: as a warp of the clock (a timing edit, or a reach
// to a point on the path) or not, and how much later the edited range now ends.
struct AppliedEdit {
  bool timing = false;
  double duration_change_s = 0.0;
  // A skeleton edit (IsSkeletonEdit), applied to the BVH motion after the retiming.
  bool skeleton = false;
  // How many timing edits came before it (its times are on their clock, ClockMap::Through).
  size_t warps_before = 0;
  // A spatial edit or removed samples on a root (or on "all"): the skeleton moves with it.
  bool moves_root = false;
};

// Ok when every edit of the list can be written as BVH for `take` (read from BVH): timing
// edits; skeleton edits (IK moves of one joint, rotates); spatial edits, samples removed and
// path scales on roots only; a spatial translation or a reach (not to a point on the path)
// on every joint, which moves the skeleton as its root moves. Otherwise kInvalidArgument
// naming the edit (its index and op), the joint and why, e.g. "edit 0 (arc_length_scale): an
// arc_length_scale on 'LeftAnkle' would move a joint that the BVH's rotations place: ...".
// A move of the root after a reach is refused too (the skeleton's moves are written
// before its IK, so the reach's target would not move with it).
Status CheckEditsWritableAsBvh(const std::vector<Edit>& edits,
                               const std::vector<AppliedEdit>& applied, const Take& take);

// Per output frame k, the input frame (a fractional row index) it shows: the input time
// clock(t_k) on the input's grid.
Eigen::VectorXd BvhSourceFrames(const Take& take, const ClockMap& clock, int64_t count);

// The take written as BVH after the edits: its record's motion retimed by `clock` over
// `count` frames (output frame k at time t_k shows the input at clock(t_k)), every root
// moved by its track's spatial edits (the edited motion at t_k minus the fitted one at
// clock(t_k); none when `root_moved` is false), and its tracks the joints' positions of the
// new motion. `fitted` and `edited` are the markers' motions before and after the edits
// (FitTakeForEdits' order). `take` is as read: its tracks, when one per joint, are the
// joints' positions at its rows (a row copied unchanged keeps them). Fails naming the frame when
// the root's motion does not cover an output frame, or as RetimeBvhMotion fails.
Result<Take> EditedBvhTake(const Take& take, const std::vector<MarkerMotions>& fitted,
                           const std::vector<MarkerMotions>& edited, const ClockMap& clock,
                           bool root_moved, int64_t count);

// What a BVH output needs to know of an edit list as it is applied: the clock of its
// timing edits, how each edit was applied, and whether a spatial edit (or removed samples)
// may have moved a root's track.
struct BvhEditTrail {
  ClockMap clock;
  std::vector<AppliedEdit> applied;
  bool root_moved = false;
  bool HasSkeletonEdits() const {
    for (const AppliedEdit& a : applied) {
      if (a.skeleton) return true;
    }
    return false;
  }
};

// Applies one edit of the list to `markers` as `mocap edit` does (remove_samples with the
// take's frames, any other op by ApplyEdit) and records it in `trail`; `duration_change_s`
// and `removed` (remove_samples' report), when given, receive what the edit did. A rotate
// on a BVH take is only recorded (the markers' fits cannot turn a joint); on a take without
// a skeleton it is refused, and so is a chain_root.
Status ApplyEditForBvh(const Edit& edit, const Take& take, std::vector<MarkerMotions>* markers,
                       std::vector<std::string>* warnings, BvhEditTrail* trail,
                       double* duration_change_s = nullptr,
                       std::vector<RemovedSamples>* removed = nullptr);

// The skeleton edits of the list applied, in order, to `out`'s motion (EditedBvhTake's
// result, on the output clock, its tracks the FK of its motion), then its tracks set to the
// joints' positions by FK at the rows the edits changed; one
// report per skeleton edit, with `edit_index` its place in the list. Fails naming the
// edit as ApplySkeletonEdit fails.
struct SkeletonEditDone {
  size_t edit_index = 0;
  SkeletonEditReport report;
};
Status ApplySkeletonEdits(const std::vector<Edit>& edits, const BvhEditTrail& trail, Take* out,
                          std::vector<SkeletonEditDone>* done);

// The whole BVH output of an edit list: CheckEditsWritableAsBvh, EditedBvhTake, then
// ApplySkeletonEdits (their reports in `skeleton`, when given, with their warnings; without
// it, each report's warnings in `warnings`, prefixed with the edit); a line in `warnings` for each
// timing edit that names joints (one clock runs every channel, so the whole skeleton is retimed).
// `edits` are the applied edits, in order.
Result<Take> EditedBvhOutput(const std::vector<Edit>& edits, const BvhEditTrail& trail,
                             const Take& take, const std::vector<MarkerMotions>& fitted,
                             const std::vector<MarkerMotions>& edited, int64_t count,
                             std::vector<std::string>* warnings,
                             std::vector<SkeletonEditDone>* skeleton = nullptr);

}  // namespace mocap::tool
