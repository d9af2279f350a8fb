// `mocap view`'s run, once its command line is parsed: the take fitted as `mocap edit` fits
// it and the edit list applied, shown in a window where drags add edits; with a script, or
// without a display, the script's events go through the same handler. At the end the edit
// list, the last frame, the state and the edited take are written as asked, each atomically.
// Returns the exit code (0 success, 1 failure, 2 usage error).
#pragma once

#include "view_args.h"

namespace mocap::tool {

int RunView(const ViewArgs& args);

}  // namespace mocap::tool
