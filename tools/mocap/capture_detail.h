// The capture kept through an edit list: what `mocap edit` writes to a marker format by
// default. A marker in no edit, and every frame outside every edit's range, is the captured
// sample itself (bit for bit, gaps as gaps, its residual kept); inside a range the edit acts
// on the capture, not on the fit: the output is the edited motion P'(t) plus the capture's
// own detail, its residual from the unedited fit (capture - P) at the capture time the output
// frame shows (through the edits' time warps, linear between two frames). Frames that a
// remove_samples took out are the refit, with no detail (they were removed as wrong).
// `--from-fit` (EditListOptions::from_fit) writes the edited fit instead, as before.
#pragma once

#include <vector>

#include "bvh_edit.h"
#include "mocap/edit/edit_list.h"
#include "mocap/take/take.h"

namespace mocap::tool {

// `out` (the edited take from the markers' edited motions at the input's frame times, as
// EditedTake builds it) with the capture's samples and detail put back, as above. `fitted`
// are the markers' motions before the edits, `trail` the list as it was applied (its timing
// warps, in order); markers[j] and fitted[j] are the j-th marker track of `take` and `out`.
void CarryCaptureDetail(const Take& take, const std::vector<Edit>& edits, const BvhEditTrail& trail,
                        const std::vector<MarkerMotions>& fitted, Take* out);

}  // namespace mocap::tool
