// Track jumps: a marker that leaves the place its donors put it (body_model.h: further than
// its tolerance) for a stretch of at least min_rows frames is cut there: each such row is
// put where the marker's best triple of donors (seen, holding their shape, not cut
// themselves there) places it, and where none can say it becomes a gap for the fills. (A
// fill that does not follow the donors would be off its place again when the output is
// cleaned a second time.) A jump is a step: the stretch begins or ends
// next to a row where the marker is home (within half its tolerance more), or at a gap; a
// marker that drifts off its place (soft tissue) is left alone. The rows of the stretch where the
// marker is where its donors put it are kept, and a stretch shorter than min_rows is left to the
// spike search (a spike is one or a few frames off everything).
#pragma once

#include <cstdint>
#include <vector>

#include "mocap/clean/body_model.h"
#include "mocap/take/take.h"

namespace mocap {

struct TrackJumpOptions {
  // Off by default for now: on the real files a cleanup's output still shows a few steps at
  // the edges of placed rows (12 spikes for the second cleanup of all of them), which
  // breaks idempotence; the config's "cut_track_jumps": true turns it on.
  bool enabled = false;
  // The shortest run of rows off the marker's place that is cut (shorter: a spike).
  int min_rows = 2;
  // Runs of one marker at most this many rows apart are reported as one jump.
  int join_rows = 5;

  // Ok, or kInvalidArgument: min_rows in [1, 1000], join_rows in [0, 100000].
  Status Validate() const;
};

struct TrackJump {
  int track = -1;
  FrameRange rows;          // the first to the last row cut
  int64_t rows_cut = 0;     // rows made gaps in it (the others kept)
  double max_off_mm = 0.0;  // the furthest the marker stood from its place
};

// The jumps of `take` by `model` (built from it, swaps repaired), cut in place (rows placed
// by the donors with residual 0, or NaN with residual -1). By track.
std::vector<TrackJump> CutTrackJumps(const BodyModel& model, const TrackJumpOptions& options,
                                     Take* take);

}  // namespace mocap
