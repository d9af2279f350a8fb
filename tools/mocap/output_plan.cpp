#include "output_plan.h"

namespace mocap::tool {

Status PlanOutputs(OutputFiles* files, const std::vector<PathRole>& inputs,
                   const std::vector<PathRole>& outputs, const std::vector<PathRole>& folders,
                   bool make_folders) {
  for (const PathRole& p : inputs) {
    if (p.path.empty()) continue;
    if (Status s = files->AddInput(p.path, p.role); !s.ok()) return s;
  }
  for (const PathRole& p : outputs) {
    if (p.path.empty()) continue;
    if (Status s = files->AddOutput(p.path, p.role, make_folders); !s.ok()) return s;
  }
  for (const PathRole& p : folders) {
    if (p.path.empty()) continue;
    if (Status s = files->AddOutputFolder(p.path, p.role); !s.ok()) return s;
  }
  return Status::Ok();
}

int RefusalExitCode(const Status& s) { return s.code() == ErrorCode::kIoError ? 1 : 2; }

}  // namespace mocap::tool
