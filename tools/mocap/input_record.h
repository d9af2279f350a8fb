// What a cleanup's input was, by content: the cleanup report's "input_file" record (its
// absolute path, size, modification time, a hash of its bytes, and the reading options),
// and how `mocap batch` compares a take with the record of an existing output. See
// docs/reports.md ("The cleanup report") and docs/commands.md ("batch").
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "mocap/io/take_file.h"
#include "mocap/status.h"

namespace mocap::tool {

// FNV-1a, 64 bits (offset basis 0xcbf29ce484222325, prime 0x100000001b3), over the bytes in
// order: well defined (published test vectors, a few lines in any language, so a report can
// be checked by hand), fast enough that hashing a take costs a small part of cleaning it,
// and no dependency. Not a cryptographic hash: it tells a changed take from the one cleaned,
// it does not defend against someone forging a collision. `h` continues an earlier hash.
constexpr uint64_t kFnv1a64Offset = 0xcbf29ce484222325ULL;
uint64_t Fnv1a64(std::string_view bytes, uint64_t h = kFnv1a64Offset);

struct InputRecord {
  std::string path;  // absolute, links resolved (std::filesystem::canonical)
  uint64_t size_bytes = 0;
  int64_t mtime_ns = 0;                                    // st_mtim, in ns since 1970
  uint64_t fnv1a64 = 0;                                    // of the bytes (Fnv1a64)
  nlohmann::json read_options = nlohmann::json::object();  // --units, --bvh-unit-mm
};

// The file's record: its size and time from the open file, then its bytes hashed (read in
// pieces, never held whole). An error names the file; a FIFO, device or folder is refused
// without being opened for reading in a way that could block.
Result<InputRecord> RecordInput(const std::string& path, const ReadTakeOptions& read);

// {"path", "size_bytes", "mtime_ns", "fnv1a64" (16 hex digits), "read_options"}.
nlohmann::ordered_json InputRecordJson(const InputRecord& r);
// The record of a report's "input_file"; false when it is missing or malformed.
bool InputRecordFromJson(const nlohmann::json& j, InputRecord* r);

// A take against the record of the output made earlier: made from this very file with
// these bytes and reading options (kSame), from this file but other bytes or options
// (kChanged: the take was edited, clean it again), or from another file (kOther).
enum class InputMatch { kSame, kChanged, kOther };
// `path` is the take as given; its bytes are hashed only when its path and size match
// the record (a touched take with the same bytes is kSame).
Result<InputMatch> MatchInput(const InputRecord& made_from, const std::string& path,
                              const ReadTakeOptions& read);

}  // namespace mocap::tool
