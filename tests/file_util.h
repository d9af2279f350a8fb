// Files and folders as bytes, for the tests that check what a command wrote and that a
// refused command left a folder as it was.
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace mocap {
namespace testing {

// The file's bytes ("" when it cannot be read).
inline std::string ReadBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes the bytes, making the folders above the file.
inline void WriteBytes(const std::filesystem::path& p, const std::string& bytes) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << bytes;
}

// Every entry under a folder, by its path relative to the folder: a regular file with its
// bytes, a link with its target, a folder or anything else with its kind.
using FolderTree = std::map<std::string, std::string>;
inline FolderTree FolderSnapshot(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  FolderTree tree;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
       ++it) {
    const std::string name = fs::relative(it->path(), dir).string();
    if (it->is_symlink()) {
      tree[name] = "link to " + fs::read_symlink(it->path()).string();
    } else if (it->is_regular_file()) {
      tree[name] = ReadBytes(it->path());
    } else if (it->is_directory()) {
      tree[name] = "folder";
    } else {
      tree[name] = "special";
    }
  }
  return tree;
}

}  // namespace testing
}  // namespace mocap
