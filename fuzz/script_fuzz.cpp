// Any text as a `mocap view --script` event script (tools/view/events.h): the events or an
// error naming the line, never a crash, whatever the numbers, words or bytes.
#include <cstdint>
#include <string>

#include "events.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  (void)mocap::view::ParseEventScript(text, "fuzz.txt");
  return 0;
}
