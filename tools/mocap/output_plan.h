// The paths of one run, checked before any work (mocap/io/output_files.h): the inputs that
// no output may resolve to, the output files, and the picture folders. Empty paths (an
// option not given) are skipped.
#pragma once

#include <string>
#include <vector>

#include "mocap/io/output_files.h"
#include "mocap/status.h"

namespace mocap::tool {

struct PathRole {
  std::string path;  // empty: not given
  std::string role;  // "the input take", "-o", "--report", ...
};

// With `make_folders`, the outputs' folders may be missing (made when staging).
Status PlanOutputs(OutputFiles* files, const std::vector<PathRole>& inputs,
                   const std::vector<PathRole>& outputs, const std::vector<PathRole>& folders = {},
                   bool make_folders = false);

// Exit code for a refused plan: 1 when an input cannot be read, 2 (usage) for an output
// the run refuses to write.
int RefusalExitCode(const Status& s);

}  // namespace mocap::tool
