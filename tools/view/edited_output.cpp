#include "edited_output.h"

#include <fmt/core.h>

#include "edit_list_job.h"
#include "mocap/io/take_file.h"

namespace mocap::view {

Result<Take> EditedOutputTake(const Document& document, const std::string& output,
                              std::vector<std::string>* warnings) {
  // The function `mocap edit` runs (edit_list_job.h), from the document's fit.
  Result<tool::EditListOutcome> outcome =
      tool::ApplyEditListToFit(document.take(), document.AppliedEdits(), document.fitted(),
                               FormatForPath(output), tool::EditListNames{});
  if (!outcome.ok()) return outcome.status();
  const std::vector<std::string> all = tool::EditListWarnings(*outcome);
  warnings->insert(warnings->end(), all.begin(), all.end());
  return std::move(outcome->take);
}

}  // namespace mocap::view
