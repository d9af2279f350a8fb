// Label swaps: two markers whose positions are exchanged (each one where the body model puts
// the other, and neither where it puts itself), three markers exchanged in a cycle, or a
// marker holding a sample that belongs to another marker while that one is missing. Found
// frame by frame with the body model (body_model.h) and relabelled back.
#pragma once

#include <vector>

#include "mocap/clean/body_model.h"
#include "mocap/take/take.h"

namespace mocap {

struct SwapOptions {
  bool enabled = true;
  // A relabelling is taken only when, after it, every marker it moves lies within this share
  // of its tolerance (BodyMarker::tolerance_mm) of where its donors put it: clearly home.
  double fit_share = 0.5;
  // Three-way cycles are looked for in a frame only when at most this many markers are off
  // their places there (the search is cubic in them).
  int max_cycle_candidates = 10;
  // A sample given to a missing marker is taken only over at least this many consecutive
  // rows. (2 would leave single stray samples to the spike search, but then a second
  // cleanup of the real files' outputs fills 15 frames the first left: kept at 1.)
  int min_gap_rows = 1;

  // Ok, or kInvalidArgument: fit_share in (0, 1], max_cycle_candidates in [0, 64],
  // min_gap_rows in [1, 1000].
  Status Validate() const;
};

enum class SwapKind {
  kPair,     // tracks[0] and tracks[1] exchanged
  kCycle,    // tracks[0] held tracks[1]'s sample, tracks[1] tracks[2]'s, tracks[2] tracks[0]'s
  kWithGap,  // tracks[0] held the sample of tracks[1], which was missing there
};

struct SwapRepair {
  SwapKind kind = SwapKind::kPair;
  std::vector<int> tracks;
  FrameRange rows;  // the consecutive rows relabelled so
};

// The swaps of `take` by `model` (built from it), relabelled in place: rows of positions,
// residuals and C3D camera masks moved back to the markers they belong to (a sample moved
// off a marker into a missing one leaves a gap). In row order, one per stretch.
std::vector<SwapRepair> RepairSwaps(const BodyModel& model, const SwapOptions& options, Take* take);

}  // namespace mocap
