// The cleanup's first pass (clean.h): the take's body model, its swaps relabelled back and
// its track jumps cut, recorded in the report with a warning each.
#pragma once

#include "mocap/clean/clean.h"

namespace mocap::internal {

// Builds the body model of `input` (when swaps or jumps are on), repairs `repaired` (a copy
// of `input`) and records the model, the repairs, their totals and their warnings in
// `report`. Errors: a user donor naming no marker of the take (BuildBodyModel).
Status RepairBody(const Take& input, const CleanOptions& options, Take* repaired,
                  CleanReport* report);

}  // namespace mocap::internal
