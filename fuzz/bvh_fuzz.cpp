// Any text: ParseBvh returns a take or an error, never crashes; a take it returns writes and
// reads back. A failure prints what refused before it aborts, so the reproducer explains
// itself.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "mocap/io/bvh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  mocap::Result<mocap::TakeRead> r = mocap::ParseBvh(text, "fuzz.bvh");
  if (!r.ok()) return 0;
  mocap::Result<std::string> written = mocap::FormatBvh(r->take);
  if (!written.ok()) {
    const std::string& why = written.status().message();
    std::fprintf(stderr, "FormatBvh refused a take ParseBvh returned: ");
    std::fwrite(why.data(), 1, why.size(), stderr);
    std::fprintf(stderr, "\n");
    std::abort();
  }
  mocap::Result<mocap::TakeRead> again = mocap::ParseBvh(*written, "rewritten.bvh");
  if (!again.ok()) {
    const std::string& why = again.status().message();
    std::fprintf(stderr, "ParseBvh refused what FormatBvh wrote: ");
    std::fwrite(why.data(), 1, why.size(), stderr);
    std::fprintf(stderr, "\n");
    std::abort();
  }
  return 0;
}
