// Any text, as mocap's CSV and as a Vicon Nexus export: a take or an error, never a crash;
// a take from mocap's layout writes and reads back.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mocap/io/csv.h"
#include "mocap/io/vicon_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)mocap::ParseViconCsv(text, "fuzz.csv");
  mocap::Result<mocap::TakeRead> r = mocap::ParseCsv(text, "fuzz.csv");
  if (!r.ok()) return 0;
  if (!mocap::ParseCsv(mocap::FormatCsv(r->take), "rewritten.csv").ok()) std::abort();
  return 0;
}
