// The take that `mocap view -o OUT` writes: the document's applied edits run again through
// the very function `mocap edit IN --edits LIST -o OUT` runs (tools/mocap/edit_list_job.h),
// from the document's fit, so the two write the same bytes for the same list. A BVH take
// written as BVH, or with skeleton edits (an IK move or a rotate of a joint) in any format,
// is written from its skeleton (bones rigid), as `mocap edit` writes it; any other take from
// the markers' edited motions.
#pragma once

#include <string>
#include <vector>

#include "document.h"
#include "mocap/status.h"
#include "mocap/take/take.h"

namespace mocap::view {

// The edited take for the output path `output` (its format from the extension). Warnings,
// without the command's prefix, go to `warnings`; an error is `mocap edit`'s for the list.
Result<Take> EditedOutputTake(const Document& document, const std::string& output,
                              std::vector<std::string>* warnings);

}  // namespace mocap::view
