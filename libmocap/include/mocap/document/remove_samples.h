// The edit list's `remove_samples`: an animator deletes a stretch of a marker's samples (a
// glitch the fit followed, a swap the capture made) and the take is refilled and refitted
// there. It works on the motion as the edits before it left it, at the take's frames:
//
// 1. Every named marker's current motion is sampled at the take's frame grid (the frames of
//    the file, extended to the motions' ends after edits that lengthened them), and the
//    frames [frame_first, frame_last] (the file's numbering) are taken out of all of them.
// 2. A stretch taken out of the inside of a piece is filled as the cleanup fills a gap
//    (FillGaps: carried by rigid partners, the other markers' current motions at those
//    frames, else a space-time Hermite), provided that it is no longer than the fill's
//    max_gap_s and a method passes its checks; else the fit bridges it when it is within
//    the fit's max_gap_s, and otherwise the piece is split there (nothing is invented over
//    a long gap). A stretch at a piece's start or end shortens the piece: nothing is
//    invented past the samples either.
// 3. The piece is refitted from its frames (samples and fill) at `refit_tolerance_mm`: at
//    every frame outside the removed ones the position stays within that of what it was;
//    the other pieces and the other markers keep their motions bit for bit. A refitted
//    piece spans the frames it covered (an end that an edit had put between two frames
//    moves to the frame before it).
#pragma once

#include <string>
#include <vector>

#include "mocap/clean/fill.h"
#include "mocap/edit/edit_list.h"
#include "mocap/status.h"
#include "mocap/take/take.h"

namespace mocap {

struct RemoveSamplesOptions {
  // Every frame's position outside the removed frames stays within this (mm, > 0) of the
  // motion before the edit: the refit's tolerance (far below a capture's noise, so the
  // refit follows the edited motion instead of smoothing it again).
  double refit_tolerance_mm = 0.05;
  // How the removed stretch is filled (the cleanup's fills, at their defaults).
  FillOptions fill;
  // The noise sigma and tolerance (mm, > 0) the fill judges partners and bounds with: the
  // current motions are fits, not captures, so a small figure (a capture's noise would be
  // some tenths of a mm).
  double fill_noise_sigma_mm = 0.1;
  double fill_tolerance_mm = 0.5;
  // Ok, or kInvalidArgument naming the first option out of its range (the fill's own,
  // FillOptions::Validate).
  Status Validate() const;
};

// What one remove_samples did to one marker.
struct RemovedSamples {
  std::string marker;
  int64_t removed = 0;  // frames that had a position and lost it
  // How the inside stretch was filled: "rigid", "space_time", "bridged by the fit", "left as
  // a gap", or "trimmed" (at a piece's end); empty when nothing was removed.
  std::string filled_by;
};

// Applies a remove_samples edit to `markers` (markers[j]: the j-th marker track of `take`,
// as FitMarkerMotions gives them), as the header says. Errors: the edit is not a
// remove_samples, a named marker is not in `markers`, or the frames are not all within the
// take's frames; nothing is changed then. A marker with no position in those frames is
// left as it is, with a line in `warnings`. `report`, when given, receives one entry per
// named marker.
Status RemoveSamples(const Edit& edit, const Take& take, std::vector<MarkerMotions>* markers,
                     std::vector<std::string>* warnings, const RemoveSamplesOptions& options = {},
                     std::vector<RemovedSamples>* report = nullptr);

// Any edit of an edit list: remove_samples by RemoveSamples, every other op by ApplyEdit at
// the take's frame rate (`duration_change_s` as ApplyEdit gives it; 0 for remove_samples).
Status ApplyTakeEdit(const Edit& edit, const Take& take, std::vector<MarkerMotions>* markers,
                     std::vector<std::string>* warnings, double* duration_change_s = nullptr,
                     const RemoveSamplesOptions& options = {});

}  // namespace mocap
