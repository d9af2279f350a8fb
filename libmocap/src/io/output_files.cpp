#include "mocap/io/output_files.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <regex>

#include "io/temporary_file.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;

const char* KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// The absolute, lexically normal form of a path (no "..", no "."), without resolving links.
std::string Normal(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  if (ec) p = path;
  return p.lexically_normal().string();
}

std::string FolderOf(const std::string& path) {
  const fs::path p(path);
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

}  // namespace

Result<FileIdentity> CheckInputFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return Status(ErrorCode::kIoError, path + ": cannot open: " + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) {
    const std::string kind = KindOf(st.st_mode);
    return Status(ErrorCode::kInvalidArgument, path + " is " + kind + ", not a file");
  }
  return FileIdentity{st.st_dev, st.st_ino};
}

namespace {

// The nearest folder of `folder` (itself or an ancestor) that exists must be a folder we may
// write in; the rest can be made.
Status CheckFolderCanBeMade(const fs::path& folder, const std::string& path) {
  fs::path f = fs::path(Normal(folder.string()));
  std::error_code ec;
  while (f.has_relative_path() && !fs::exists(f, ec)) f = f.parent_path();
  struct stat st {};
  if (::stat(f.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    return Status(ErrorCode::kIoError, path + ": " + f.string() + " is not a folder");
  }
  if (::access(f.c_str(), W_OK) != 0) {
    return Status(ErrorCode::kIoError,
                  path + ": cannot create folders in " + f.string() + ": " + std::strerror(errno));
  }
  return Status::Ok();
}

// ResolveOutputPath, where a missing folder is fine when `folder_may_be_made`.
Result<std::string> Resolve(const std::string& path, bool folder_may_be_made) {
  if (path.empty()) return Status(ErrorCode::kInvalidArgument, "an output path is empty");
  // Links followed one by one, so that a link to a file not made yet (dangling) is followed
  // too: its target is created, the link stays.
  std::string target = path;
  struct stat st {};
  for (int hops = 0; ::lstat(target.c_str(), &st) == 0 && S_ISLNK(st.st_mode); ++hops) {
    std::error_code ec;
    const fs::path link = fs::read_symlink(target, ec);
    if (ec || hops == 40) {
      return Status(ErrorCode::kIoError, path + ": cannot follow the symbolic link" +
                                             (ec ? ": " + ec.message() : " (a loop)"));
    }
    target = (link.is_absolute() ? link : fs::path(target).parent_path() / link)
                 .lexically_normal()
                 .string();
  }
  if (::stat(target.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) {
      const std::string kind = KindOf(st.st_mode);
      return Status(ErrorCode::kInvalidArgument,
                    path + " is " + kind +
                        "; mocap writes only regular files, and never replaces anything else");
    }
  } else if (errno != ENOENT && errno != ENOTDIR) {
    return Status(ErrorCode::kIoError,
                  path + ": cannot check the output path: " + std::strerror(errno));
  }
  const std::string folder = FolderOf(target);
  if (::stat(folder.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    if (::access(folder.c_str(), W_OK) != 0) {
      return Status(ErrorCode::kIoError,
                    path + ": cannot write in the folder " + folder + ": " + std::strerror(errno));
    }
  } else if (::stat(folder.c_str(), &st) == 0) {
    return Status(ErrorCode::kIoError, path + ": " + folder + " is not a folder");
  } else if (!folder_may_be_made) {
    return Status(ErrorCode::kIoError, path + ": the folder " + folder + " does not exist");
  } else if (Status s = CheckFolderCanBeMade(folder, path); !s.ok()) {
    return s;
  }
  return target;
}

}  // namespace

Result<std::string> ResolveOutputPath(const std::string& path) { return Resolve(path, false); }

OutputFiles::~OutputFiles() {
  if (!committed_) Discard();
}

Status OutputFiles::AddInput(const std::string& path, const std::string& role) {
  Result<FileIdentity> id = CheckInputFile(path);
  if (!id.ok()) return id.status();
  inputs_.emplace_back(*id, role + " " + path);
  return Status::Ok();
}

Status OutputFiles::CheckOutput(const std::string& path, const std::string& role, bool make_folder,
                                std::string* resolved) const {
  Result<std::string> target = Resolve(path, make_folder);
  if (!target.ok()) return Status(target.status().code(), role + " " + target.status().message());
  struct stat st {};
  if (::stat(target->c_str(), &st) == 0) {
    const FileIdentity id{st.st_dev, st.st_ino};
    for (const auto& [input, name] : inputs_) {
      if (input == id) {
        return Status(ErrorCode::kInvalidArgument,
                      role + " " + path + " is " + name +
                          "; mocap never writes over its inputs: choose another output path");
      }
    }
  }
  const std::string normal = Normal(*target);
  for (size_t i = 0; i < outputs_.size(); ++i) {
    if (outputs_[i] == normal) {
      return Status(ErrorCode::kInvalidArgument, role + " " + path + " is also " + roles_[i] +
                                                     ": every output needs a path of its own");
    }
  }
  *resolved = normal;
  return Status::Ok();
}

Status OutputFiles::AddOutput(const std::string& path, const std::string& role, bool make_folder) {
  std::string resolved;
  if (Status s = CheckOutput(path, role, make_folder, &resolved); !s.ok()) return s;
  std::error_code ec;
  const std::string canonical = fs::weakly_canonical(resolved, ec).string();
  for (size_t i = 0; i < folders_.size(); ++i) {
    if (folders_[i] == canonical) {
      return Status(ErrorCode::kInvalidArgument, role + " " + path + " is also the folder " +
                                                     folder_roles_[i] +
                                                     ": every output needs a path of its own");
    }
  }
  outputs_.push_back(resolved);
  roles_.push_back(role + " " + path);
  return Status::Ok();
}

Status OutputFiles::MakeFolders(const std::string& folder) {
  // Made from the outermost missing folder in, each recorded so that Discard removes it.
  std::error_code ec;
  std::vector<fs::path> missing;
  for (fs::path f = folder; f.has_relative_path() && !fs::exists(f, ec); f = f.parent_path())
    missing.push_back(f);
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    const bool made = fs::create_directory(*it, ec);
    if (ec) {
      return Status(ErrorCode::kIoError,
                    it->string() + ": cannot create the folder: " + ec.message());
    }
    // Not made and no error: another process made it meanwhile (a racing batch). It is a
    // folder we may use, and not ours to remove on Discard.
    if (!made) {
      if (!fs::is_directory(*it, ec)) {
        return Status(ErrorCode::kIoError,
                      it->string() + ": cannot create the folder: something else appeared there");
      }
      continue;
    }
    made_folders_.push_back(it->string());
  }
  return Status::Ok();
}

Status OutputFiles::AddOutputFolder(const std::string& dir, const std::string& role) {
  if (dir.empty()) return Status(ErrorCode::kInvalidArgument, role + ": the folder name is empty");
  struct stat st {};
  if (::stat(dir.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode))
      return Status(ErrorCode::kInvalidArgument, role + " " + dir + ": exists and is not a folder");
  } else if (Status s = CheckFolderCanBeMade(dir, role + " " + dir); !s.ok()) {
    return s;
  }
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(Normal(dir), ec);
  const std::string folder = ec ? Normal(dir) : canonical.string();
  for (size_t i = 0; i < outputs_.size(); ++i) {
    if (fs::weakly_canonical(outputs_[i], ec).string() == folder) {
      return Status(ErrorCode::kInvalidArgument,
                    role + " " + dir + " is also " + roles_[i] +
                        ": a folder of pictures cannot be an output file too");
    }
  }
  folders_.push_back(folder);
  folder_roles_.push_back(role + " " + dir);
  return Status::Ok();
}

Status OutputFiles::Stage(const std::string& path, std::string_view contents) {
  std::string target;
  auto declared = std::find(outputs_.begin(), outputs_.end(), Normal(path));
  if (declared == outputs_.end()) {
    // Resolved through links, the path may still be a declared one.
    Result<std::string> r = Resolve(path, true);
    if (r.ok()) declared = std::find(outputs_.begin(), outputs_.end(), Normal(*r));
  }
  if (declared != outputs_.end()) {
    target = *declared;
  } else {
    // A file of a declared folder: checked now, as AddOutput would.
    std::error_code ec;
    const fs::path folder = fs::weakly_canonical(FolderOf(Normal(path)), ec);
    if (std::find(folders_.begin(), folders_.end(), folder.string()) == folders_.end()) {
      return Status(ErrorCode::kInvalidArgument, path + ": not one of this run's declared outputs");
    }
    if (Status s = CheckOutput(path, "picture", true, &target); !s.ok()) return s;
    outputs_.push_back(target);
    roles_.push_back("picture " + path);
  }
  if (Status s = MakeFolders(FolderOf(target)); !s.ok()) return s;
  Result<std::string> temp = internal::WriteTemporaryBeside(target, contents);
  if (!temp.ok()) return Status(temp.status().code(), path + ": " + temp.status().message());
  staged_.push_back({*temp, target});
  return Status::Ok();
}

Status OutputFiles::Commit() {
  for (size_t i = 0; i < staged_.size(); ++i) {
    if (std::rename(staged_[i].temp.c_str(), staged_[i].target.c_str()) != 0) {
      const Status s(ErrorCode::kIoError,
                     staged_[i].target +
                         ": cannot rename the temporary file into place: " + std::strerror(errno));
      for (size_t j = i; j < staged_.size(); ++j) ::unlink(staged_[j].temp.c_str());
      staged_.clear();
      committed_ = true;
      return s;
    }
  }
  // The folders written to are swept of what killed runs left there (output_files.h).
  std::vector<std::string> swept;
  for (const Staged& st : staged_) {
    const std::string folder = FolderOf(st.target);
    if (std::find(swept.begin(), swept.end(), folder) != swept.end()) continue;
    swept.push_back(folder);
    RemoveStaleTemporaries(folder, false);
  }
  staged_.clear();
  committed_ = true;
  return Status::Ok();
}

void OutputFiles::Discard() {
  for (const Staged& s : staged_) ::unlink(s.temp.c_str());
  staged_.clear();
  std::error_code ec;
  for (auto it = made_folders_.rbegin(); it != made_folders_.rend(); ++it)
    fs::remove(*it, ec);  // only if empty
  made_folders_.clear();
}

int RemoveStaleTemporaries(const std::string& dir, bool recursive) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  const std::string host = internal::TemporaryHostName();
  static const std::regex kPattern(R"(^\.mocap-tmp\.([^.]+)\.([0-9]{1,10})\..+\.[A-Za-z0-9]{6}$)");
  const auto day_ago = fs::file_time_type::clock::now() - std::chrono::hours(24);
  int removed = 0;
  for (auto it =
           fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (!recursive && it->is_directory(ec)) it.disable_recursion_pending();
    if (!it->is_regular_file(ec) || it->is_symlink(ec)) continue;
    const std::string name = it->path().filename().string();
    std::smatch m;
    if (!std::regex_match(name, m, kPattern)) continue;
    bool stale = false;
    if (m[1].str() == host) {
      const long pid = std::stol(m[2].str());
      stale = pid != static_cast<long>(::getpid()) && ::kill(static_cast<pid_t>(pid), 0) != 0 &&
              errno == ESRCH;
    } else {
      std::error_code tec;
      const auto when = fs::last_write_time(it->path(), tec);
      stale = !tec && when < day_ago;
    }
    if (stale && fs::remove(it->path(), ec)) ++removed;
  }
  return removed;
}

}  // namespace mocap
