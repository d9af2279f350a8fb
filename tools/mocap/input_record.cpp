// The record of a cleanup's input (input_record.h): size, time and FNV-1a 64 of the bytes.
#include "input_record.h"

#include <fcntl.h>
#include <fmt/core.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

namespace mocap::tool {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

Status Failed(const std::string& path, const std::string& what) {
  return Status(ErrorCode::kIoError, path + ": " + what + ": " + std::strerror(errno));
}

// Unordered, so that a record read back compares equal whatever its keys' order.
nlohmann::json ReadOptionsJson(const ReadTakeOptions& read) {
  using J = nlohmann::json;
  return {{"units", read.csv_units ? J(CsvUnitsName(*read.csv_units)) : J(nullptr)},
          {"bvh_unit_mm", read.bvh_unit_mm ? J(*read.bvh_unit_mm) : J(nullptr)}};
}

// Closes the descriptor however the record ends.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

uint64_t Fnv1a64(std::string_view bytes, uint64_t h) {
  constexpr uint64_t kPrime = 0x100000001b3ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= kPrime;
  }
  return h;
}

Result<InputRecord> RecordInput(const std::string& path, const ReadTakeOptions& read) {
  // O_NONBLOCK: opening a FIFO does not wait for a writer (it is refused just below).
  const Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) return Failed(path, "cannot open");
  struct stat st {};
  if (::fstat(file.fd, &st) != 0) return Failed(path, "cannot check the file");
  if (!S_ISREG(st.st_mode))
    return Status(ErrorCode::kInvalidArgument, path + " is not a regular file");
  InputRecord r;
  std::error_code ec;
  const fs::path canonical = fs::canonical(path, ec);
  r.path = ec ? fs::absolute(path).lexically_normal().string() : canonical.string();
  r.size_bytes = static_cast<uint64_t>(st.st_size);
  r.mtime_ns = static_cast<int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  r.read_options = ReadOptionsJson(read);
  std::vector<char> buffer(1 << 20);
  uint64_t h = kFnv1a64Offset;
  for (;;) {
    const ssize_t got = ::read(file.fd, buffer.data(), buffer.size());
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) return Failed(path, "cannot read");
    if (got == 0) break;
    h = Fnv1a64(std::string_view(buffer.data(), static_cast<size_t>(got)), h);
  }
  r.fnv1a64 = h;
  return r;
}

Json InputRecordJson(const InputRecord& r) {
  return {{"path", r.path},
          {"size_bytes", r.size_bytes},
          {"mtime_ns", r.mtime_ns},
          {"fnv1a64", fmt::format("{:016x}", r.fnv1a64)},
          {"read_options", Json(r.read_options)}};
}

bool InputRecordFromJson(const nlohmann::json& j, InputRecord* r) {
  if (!j.is_object() || !j.contains("path") || !j["path"].is_string() ||
      !j.contains("size_bytes") || !j["size_bytes"].is_number_unsigned() ||
      !j.contains("mtime_ns") || !j["mtime_ns"].is_number_integer() || !j.contains("fnv1a64") ||
      !j["fnv1a64"].is_string() || !j.contains("read_options") || !j["read_options"].is_object())
    return false;
  const std::string hex = j["fnv1a64"].get<std::string>();
  if (hex.size() != 16 || hex.find_first_not_of("0123456789abcdef") != std::string::npos)
    return false;
  r->path = j["path"].get<std::string>();
  r->size_bytes = j["size_bytes"].get<uint64_t>();
  r->mtime_ns = j["mtime_ns"].get<int64_t>();
  r->fnv1a64 = std::stoull(hex, nullptr, 16);
  r->read_options = j["read_options"];
  return true;
}

Result<InputMatch> MatchInput(const InputRecord& made_from, const std::string& path,
                              const ReadTakeOptions& read) {
  std::error_code ec;
  const fs::path canonical = fs::canonical(path, ec);
  if (ec) return Status(ErrorCode::kIoError, path + ": cannot open: " + ec.message());
  if (canonical.string() != made_from.path) return InputMatch::kOther;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return Failed(path, "cannot check the file");
  if (static_cast<uint64_t>(st.st_size) != made_from.size_bytes ||
      ReadOptionsJson(read) != made_from.read_options)
    return InputMatch::kChanged;
  // Same size: the bytes decide, whatever the time says (a take touched, copied back from a
  // backup or checked out again is the take that was cleaned).
  Result<InputRecord> now = RecordInput(path, read);
  if (!now.ok()) return now.status();
  return now->fnv1a64 == made_from.fnv1a64 && now->size_bytes == made_from.size_bytes
             ? InputMatch::kSame
             : InputMatch::kChanged;
}

}  // namespace mocap::tool
