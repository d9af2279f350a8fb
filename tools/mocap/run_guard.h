// What every subcommand shares at its boundary: no exception escapes (each becomes exit 1
// with the command, the file and the reason), and a failed write to stdout or stderr is a
// failure too (`mocap info t.csv > /dev/full` exits 1).
#pragma once

#include <functional>
#include <string>

namespace mocap::tool {

// Runs a subcommand; `command` is "mocap clean", `file` the take it works on (may be empty).
int RunGuarded(const std::string& command, const std::string& file,
               const std::function<int()>& run);

}  // namespace mocap::tool
