#include "mocap/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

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
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return IoError(path, "cannot open for reading");
  // Sized once from the file's length and read straight into place (a stream copy grew
  // the buffer by doubling, moving the bytes each time); a file that grows while it is
  // read is read to its end all the same.
  struct stat st {};
  std::string bytes;
  if (::fstat(fd, &st) == 0 && st.st_size > 0) bytes.resize(static_cast<size_t>(st.st_size));
  size_t have = 0;
  char probe[4096];  // at the expected end: is there more? (without growing the buffer first)
  for (;;) {
    const bool full = have == bytes.size();
    const ssize_t got = full ? ::read(fd, probe, sizeof(probe))
                             : ::read(fd, bytes.data() + have, bytes.size() - have);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      Status s = IoError(path, "cannot read");
      ::close(fd);
      return s;
    }
    if (got == 0) break;
    if (full) {
      bytes.resize(std::max<size_t>(2 * bytes.size(), 1 << 16));
      std::memcpy(bytes.data() + have, probe, static_cast<size_t>(got));
    }
    have += static_cast<size_t>(got);
  }
  ::close(fd);
  bytes.resize(have);
  return bytes;
}

}  // namespace mocap
