// Any text: ParseBvh returns a take or an error, never crashes; a take it returns writes and
// reads back.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mocap/io/bvh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  mocap::Result<mocap::TakeRead> r = mocap::ParseBvh(text, "fuzz.bvh");
  if (!r.ok()) return 0;
  mocap::Result<std::string> written = mocap::FormatBvh(r->take);
  if (!written.ok() || !mocap::ParseBvh(*written, "rewritten.bvh").ok()) std::abort();
  return 0;
}
