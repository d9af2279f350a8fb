// Writing files without ever leaving a half-written one: the bytes go to a temporary file in
// the same folder, are flushed to disk, and the temporary is renamed over the destination.
// A crash or kill leaves either the old file or the new one, never a mix.
#pragma once

#include <string>
#include <string_view>

#include "mocap/status.h"

namespace mocap {

Status WriteFileAtomically(const std::string& path, std::string_view contents);

// The whole file as bytes; an error names the file and what failed.
Result<std::string> ReadFileToString(const std::string& path);

}  // namespace mocap
