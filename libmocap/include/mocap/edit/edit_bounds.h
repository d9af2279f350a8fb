// The numbers of an edit held to what the edit engine can represent, before any work: every
// entry point (the edit list's parser, ApplyEdit, ApplySkeletonEdit) checks them, so the CLI,
// the Python module and the viewer refuse the same edits with the same message.
//
// The bounds come from the clock's doubles. Near a clock reading of M seconds the engine
// resolves times to its grain, 2^-30 M (2^22 ulps of M, and far above the 10^-12 of a curve's
// domain within which the curve code snaps knots together; never finer than 2^-30 of the
// shortest frame interval a take may have, 1 / kMaxFrameRateHz). Every knot an op creates
// must lie at least a grain from the next, after every transformation the op applies:
// - range_s: finite, at least 8 grains wide (the displacement functions put knots at
//   quarters of the parts of the range);
// - time_s: at least 8 grains inside either end of the range (the knots at quarters of
//   [start, time_s] and [time_s, end] are then a grain apart or more);
// - shape.k: 0, or k times half the range at least a grain (the plateau it makes);
// - a time scale (time_scale's factor or duration_s, time_arc_length_scale's factor): the
//   scaled range finite and wide enough for the end correction's knots (correction_k / 4 of
//   it, and 1 - 2 correction_k of it unless correction_k is 0.5) to be a grain apart;
//   arc_length_scale's correction over the range itself likewise;
// - with the take known (EditTake): the take after a time scale no longer than a take may
//   be (CheckTakeSize at its frame rate).
// Bounds that depend on the motion itself (a factor that squeezes one of its segments, a
// move that leaves the path) are the ops' own refusals, which name the allowed interval.
#pragma once

#include <optional>
#include <string>

#include "mocap/edit/edit_list.h"
#include "mocap/status.h"

namespace mocap {

// The time grain of the edit engine near clock reading `magnitude_s` (s), as above.
double EditTimeGrain(double magnitude_s);

// What an entry point knows of the take an edit applies to.
struct EditTake {
  TimeRange span;      // the time span of the motions the edit may change (s)
  double rate_hz = 0;  // the take's frame rate; 0: unknown (no size bound)
  double markers = 0;  // how many tracks the take holds (the size bound)
};

// Ok, or kInvalidArgument "field 'F': VALUE ...; allowed: BOUND" for the first number of
// `edit` out of its bounds (see above). `take`, when given, adds its span to the clock
// readings that set the grain and bounds the take's new length.
Status CheckEditBounds(const Edit& edit, const std::optional<EditTake>& take = std::nullopt);

}  // namespace mocap
