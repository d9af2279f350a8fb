// Any bytes: ParseC3d returns a take or an error, never crashes; a take it returns writes
// and reads back.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mocap/io/c3d.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  mocap::Result<mocap::TakeRead> r = mocap::ParseC3d(bytes, "fuzz.c3d");
  if (!r.ok()) return 0;
  mocap::Result<std::string> written = mocap::FormatC3d(r->take);
  if (written.ok() && !mocap::ParseC3d(*written, "rewritten.c3d").ok()) std::abort();
  return 0;
}
