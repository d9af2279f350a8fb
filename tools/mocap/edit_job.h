// One take's edit as `mocap edit` runs it, shared with `mocap view` so that the window shows
// exactly what `mocap edit IN --edits LIST -o OUT` writes: the markers fitted, the edits
// applied in order, and the edited motions resampled at the input's frames.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mocap/edit/edit_list.h"
#include "mocap/fit/fit.h"
#include "mocap/take/take.h"

namespace mocap::tool {

// Every marker of `take` fitted as `mocap edit` fits it (FitMarkerMotions), and in
// `warnings` one line for each marker that has valid samples but no fitted motion: no edit
// can move it, and it is written as captured where no edit acts and as gaps elsewhere when
// `capture_kept` (capture_detail.h, the default output), as gaps throughout otherwise
// (--from-fit). `file` names the take in errors.
Result<std::vector<MarkerMotions>> FitTakeForEdits(const Take& take, const FitOptions& options,
                                                   const std::string& file,
                                                   std::vector<std::string>* warnings,
                                                   bool capture_kept = true);

// The number of output frames: the input's grid over the edited duration (its end moved by
// `duration_change_s`, or further if some marker's motion now ends later still). An error
// (without a file name) when that take would be too large.
Result<int64_t> EditedFrameCount(const Take& take, const std::vector<MarkerMotions>& markers,
                                 double duration_change_s);

// The edited take of `count` frames: the markers' edited motions resampled at the frames
// (markers[j] is the j-th marker track; rows no piece covers are gaps), the other points as
// read, cut or padded with gaps; a C3D record's camera masks at the new count and its
// analog channels left out when the duration changed (a line in `warnings`, without the
// command's prefix).
Take EditedTake(const Take& take, const std::vector<MarkerMotions>& markers, int64_t count,
                std::vector<std::string>* warnings);

}  // namespace mocap::tool
