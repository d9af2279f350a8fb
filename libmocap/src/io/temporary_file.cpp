#include "io/temporary_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace mocap::internal {

std::string TemporaryHostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof(name) - 1) != 0 || name[0] == '\0') return "host";
  std::string host(name);
  for (char& c : host) {
    if (c == '.' || c == '/') c = '_';
  }
  return host;
}

Result<std::string> WriteTemporaryBeside(const std::string& target, std::string_view contents) {
  namespace fs = std::filesystem;
  const fs::path p(target);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  // The target's name, cut so that the temporary's name stays within NAME_MAX.
  std::string name = p.filename().string().substr(0, 160);
  std::string temp = (dir / (".mocap-tmp." + TemporaryHostName().substr(0, 40) + "." +
                             std::to_string(::getpid()) + "." + name + ".XXXXXX"))
                         .string();
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) {
    return Status(ErrorCode::kIoError, "cannot create a temporary file in " + dir.string() + ": " +
                                           std::strerror(errno));
  }
  auto fail = [&](const char* what) {
    Status s(ErrorCode::kIoError, std::string(what) + ": " + std::strerror(errno));
    ::close(fd);
    ::unlink(temp.c_str());
    return s;
  };
  const char* data = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("cannot write");
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  // Readable by others like an ordinary new file (mkstemp creates 0600).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(fd, 0666 & ~mask) != 0) return fail("cannot set the permissions");
  if (::fsync(fd) != 0) return fail("cannot flush");
  if (::close(fd) != 0) {
    Status s(ErrorCode::kIoError, std::string("cannot flush: ") + std::strerror(errno));
    ::unlink(temp.c_str());
    return s;
  }
  return temp;
}

}  // namespace mocap::internal
