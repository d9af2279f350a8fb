#include "edited_output.h"

#include <fmt/core.h>

#include "bvh_edit.h"
#include "edit_job.h"
#include "mocap/io/take_file.h"

namespace mocap::view {

Result<Take> EditedOutputTake(const Document& document, const std::string& output,
                              std::vector<std::string>* warnings) {
  const Take& take = document.take();
  const std::vector<Edit> edits = document.AppliedEdits();
  // As command_edit.cpp's ApplyEditList: each edit applied to the fit in order, recorded.
  std::vector<MarkerMotions> markers = document.fitted();
  tool::BvhEditTrail trail;
  double duration_change = 0.0;
  for (size_t i = 0; i < edits.size(); ++i) {
    std::vector<std::string> edit_warnings;
    double change = 0.0;
    if (Status s = tool::ApplyEditForBvh(edits[i], take, &markers, &edit_warnings, &trail, &change);
        !s.ok()) {
      return Status(s.code(),
                    fmt::format("edit {} ({}): {}", i, EditOpName(edits[i].op), s.message()));
    }
    duration_change += change;
  }
  Result<int64_t> count = tool::EditedFrameCount(take, markers, duration_change);
  if (!count.ok()) return count.status();
  // As command_edit.cpp's RunEdit: from the skeleton for a BVH output, or for any output of a
  // BVH take with skeleton edits.
  const bool bvh_out =
      take.bvh && (FormatForPath(output) == TakeFormat::kBvh || trail.HasSkeletonEdits());
  if (!bvh_out) return tool::EditedTake(take, markers, *count, warnings);
  return tool::EditedBvhOutput(edits, trail, take, document.fitted(), markers, *count, warnings);
}

}  // namespace mocap::view
