// Any text, as an edit list and as a batch manifest (and each manifest entry's options as
// cleanup options): a list or an error, never a crash, whatever the nesting or the numbers;
// and an edit list read, written back and read again is the same list.
#include <cstdint>
#include <string>

#include "batch_takes.h"
#include "clean_options.h"
#include "edit_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // An edit list read is written back (mocap view --save-edits) to text that reads back to
  // the same list: writing it again gives the same text.
  if (mocap::Result<std::vector<mocap::Edit>> edits = mocap::tool::ParseEditList(text, "fuzz.json");
      edits.ok()) {
    const std::string saved = mocap::tool::EditListText(*edits);
    mocap::Result<std::vector<mocap::Edit>> back = mocap::tool::ParseEditList(saved, "saved.json");
    if (!back.ok() || mocap::tool::EditListText(*back) != saved) __builtin_trap();
  }
  mocap::Result<std::vector<mocap::tool::ManifestEntry>> entries =
      mocap::tool::ParseManifest(text, "fuzz.json");
  if (entries.ok()) {
    for (const mocap::tool::ManifestEntry& e : *entries) {
      mocap::CleanOptions options;
      (void)mocap::tool::ApplyCleanOptionsJson(e.options, "fuzz.json", &options);
    }
  }
  return 0;
}
