#include "mocap/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/temporary_file.h"
#include "mocap/io/output_files.h"

namespace mocap {
namespace {

Status IoError(const std::string& path, const std::string& what) {
  return {ErrorCode::kIoError, path + ": " + what + ": " + std::strerror(errno)};
}

}  // namespace

Status WriteFileAtomically(const std::string& path, std::string_view contents) {
  // A link is followed (its target replaced), never replaced; a folder, device, FIFO or
  // socket at the path is refused.
  Result<std::string> target = ResolveOutputPath(path);
  if (!target.ok()) return target.status();
  Result<std::string> temp = internal::WriteTemporaryBeside(*target, contents);
  if (!temp.ok()) return Status(temp.status().code(), path + ": " + temp.status().message());
  if (std::rename(temp->c_str(), target->c_str()) != 0) {
    Status s = IoError(path, "cannot rename the temporary file into place");
    ::unlink(temp->c_str());
    return s;
  }
  return Status::Ok();
}

Result<std::string> ReadFileToString(const std::string& path) {
  if (Result<FileIdentity> id = CheckInputFile(path); !id.ok()) return id.status();
  std::ifstream in(path, std::ios::binary);
  if (!in) return IoError(path, "cannot open for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return IoError(path, "cannot read");
  return buffer.str();
}

}  // namespace mocap
