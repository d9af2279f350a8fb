// Any text, as an edit list and as a batch manifest (and each manifest entry's options as
// cleanup options): a list or an error, never a crash, whatever the nesting or the numbers.
#include <cstdint>
#include <string>

#include "batch_takes.h"
#include "clean_options.h"
#include "edit_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  (void)mocap::tool::ParseEditList(text, "fuzz.json");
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
