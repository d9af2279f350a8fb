// Any text: ParseTrc returns a take or an error, never crashes; a take it returns writes and
// reads back.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mocap/io/trc.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  mocap::Result<mocap::TakeRead> r = mocap::ParseTrc(text, "fuzz.trc");
  if (!r.ok()) return 0;
  if (!mocap::ParseTrc(mocap::FormatTrc(r->take, "fuzz.trc"), "rewritten.trc").ok()) std::abort();
  return 0;
}
