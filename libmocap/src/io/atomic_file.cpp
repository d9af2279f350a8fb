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

namespace mocap {
namespace {

Status IoError(const std::string& path, const std::string& what) {
  return {ErrorCode::kIoError, path + ": " + what + ": " + std::strerror(errno)};
}

}  // namespace

Status WriteFileAtomically(const std::string& path, std::string_view contents) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // mkstemp: a unique name in the destination's folder, so that rename() stays atomic.
  std::string temp = (dir / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) return IoError(path, "cannot create a temporary file in " + dir.string());
  const char* data = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      Status s = IoError(path, "cannot write");
      ::close(fd);
      ::unlink(temp.c_str());
      return s;
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  // Readable by others like an ordinary new file (mkstemp creates 0600).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    Status s = IoError(path, "cannot flush");
    ::unlink(temp.c_str());
    return s;
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    Status s = IoError(path, "cannot rename the temporary file into place");
    ::unlink(temp.c_str());
    return s;
  }
  return Status::Ok();
}

Result<std::string> ReadFileToString(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return IoError(path, "cannot open for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return IoError(path, "cannot read");
  return buffer.str();
}

}  // namespace mocap
