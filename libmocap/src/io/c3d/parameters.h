// The C3D parameter section: groups and parameters, parsed and serialised (not installed).
#pragma once

#include <string>
#include <vector>

#include "mocap/status.h"
#include "mocap/take/c3d_record.h"

namespace mocap::internal {

// Parses the records of a parameter section. `records` points just past the section's
// 4-byte header, `size` bytes long, at byte `file_offset` of the file (for messages).
// `*used` receives how many of the bytes the records occupy (to the end of the last one).
Status ParseC3dParameters(const uint8_t* records, size_t size, size_t file_offset,
                          C3dProcessor processor, const std::string& source, C3dRecord* record,
                          std::vector<std::string>* warnings, size_t* used);

// The records of a parameter section for `record` in the processor's byte order, ending
// with a terminating zero byte pair (no 4-byte header, no padding). Fails for a record
// longer than its 16-bit offset can span.
Status SerializeC3dParameters(const C3dRecord& record, C3dProcessor processor,
                              std::vector<uint8_t>* out);

}  // namespace mocap::internal
