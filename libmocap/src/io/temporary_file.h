// The temporaries of atomic writes (atomic_file.h, output_files.h): a new file beside the
// target, named `.mocap-tmp.HOST.PID.NAME.XXXXXX` so that leftovers of a killed run can be
// told from anybody else's files (RemoveStaleTemporaries).
#pragma once

#include <string>
#include <string_view>

#include "mocap/status.h"

namespace mocap::internal {

// This machine's name as it appears in temporaries (dots and slashes replaced).
std::string TemporaryHostName();

// Writes the bytes to a new temporary file in the target's folder, readable like an ordinary
// new file, flushed to disk. Returns its path; on failure nothing is left.
Result<std::string> WriteTemporaryBeside(const std::string& target, std::string_view contents);

}  // namespace mocap::internal
