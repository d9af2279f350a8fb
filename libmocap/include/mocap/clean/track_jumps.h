// Track jumps: a marker that leaves the place its donors put it (body_model.h: further than
// its tolerance) for a stretch of at least min_rows frames is cut there: each run of such
// rows is put where one triple of the marker's donors places it (the triple that places
// the marker best just before and after the run, within its tolerance, and whose
// donors are seen, hold their shape and are not cut themselves), plus the marker's own
// offset from that place at both ends, blended across the run, so that it meets its kept
// samples without a step. A run no triple places so is left as captured (the donors cannot
// say where it belongs). The rows of the stretch where the marker is home are kept, and a
// stretch shorter than min_rows is left to the spike search (a spike is one or a few frames
// off everything). A jump is a step: the stretch begins or ends next to a row where the
// marker is closer to home by half its tolerance), or at a gap; a marker that drifts off
// its place (soft tissue) is left alone.
#pragma once

#include <cstdint>
#include <vector>

#include "mocap/clean/body_model.h"
#include "mocap/take/take.h"

namespace mocap {

struct TrackJumpOptions {
  bool enabled = true;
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

// The jumps of `take` by `model` (built from it, swaps repaired), placed in place (the rows
// cut get residual 0). Each jump's rows run from its first to its last placed row. By track.
std::vector<TrackJump> CutTrackJumps(const BodyModel& model, const TrackJumpOptions& options,
                                     Take* take);

}  // namespace mocap
