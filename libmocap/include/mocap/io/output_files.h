// The outputs of one run, made safe: no output may be one of the run's inputs, no output may
// replace anything but a regular file, and nothing appears at an output path until every
// output of the run is ready, so a run that fails leaves nothing new behind.
//
//   OutputFiles out;
//   out.AddInput("take.c3d", "the input take");   // what no output may resolve to
//   out.AddOutput("clean.csv", "-o");             // checked now, before any work
//   out.AddOutput("clean.json", "--report");
//   ... the work ...
//   out.Stage("clean.csv", bytes);                // into a temporary beside the target
//   out.Stage("clean.json", report);
//   out.Commit();                                 // every staged file renamed into place
//
// Destroying the set without a Commit removes its temporaries (and any folder it made).
// Temporaries are named `.mocap-tmp.HOST.PID.NAME.XXXXXX`, so a later run can tell a killed
// run's leftovers (RemoveStaleTemporaries) from anybody else's files.
#pragma once

#include <sys/types.h>

#include <string>
#include <string_view>
#include <vector>

#include "mocap/status.h"

namespace mocap {

// What a path names: a regular file (through links), and its device and inode.
struct FileIdentity {
  dev_t device = 0;
  ino_t inode = 0;
  bool operator==(const FileIdentity& o) const { return device == o.device && inode == o.inode; }
};

// An input file must exist and be a regular file (a folder, FIFO, device or socket is an
// error naming the path and what it is), so that reading it can neither hang nor surprise.
Result<FileIdentity> CheckInputFile(const std::string& path);

// Where writing `path` would put the bytes: `path` itself, or, when it is a symbolic link,
// the file the link points to (links are followed, never replaced). An error when the
// target exists and is not a regular file, or when its folder does not exist.
Result<std::string> ResolveOutputPath(const std::string& path);

class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();

  // `role` names the path in messages ("the input take", "--config").
  Status AddInput(const std::string& path, const std::string& role);
  // Checks an output now: its folder exists and is writable (or, with `make_folder`, can be
  // made when staging); it is not a folder, device, FIFO or socket; it is not (through
  // links) any input; no other output resolves to it.
  Status AddOutput(const std::string& path, const std::string& role, bool make_folder = false);
  // A folder whose files are not known yet (pictures): it exists as a folder, or its parent
  // does, so it can be made; it is not an input's folder file. Its files are checked as
  // they are staged.
  Status AddOutputFolder(const std::string& dir, const std::string& role);

  // Writes the bytes to a temporary file beside the output. The path must have been added,
  // or lie directly inside an added folder (then it is checked here as AddOutput would).
  Status Stage(const std::string& path, std::string_view contents);
  // Renames every staged temporary into place, in the order staged.
  Status Commit();
  // Removes the staged temporaries (also done by the destructor when not committed).
  void Discard();

  const std::vector<std::string>& outputs() const { return outputs_; }

 private:
  struct Staged {
    std::string temp, target;
  };
  Status CheckOutput(const std::string& path, const std::string& role, bool make_folder,
                     std::string* resolved) const;
  Status MakeFolders(const std::string& folder);

  std::vector<std::pair<FileIdentity, std::string>> inputs_;  // identity, "role path"
  std::vector<std::string> outputs_;                          // resolved output paths
  std::vector<std::string> roles_;                            // their roles
  std::vector<std::string> folders_;                          // output folders (normalised)
  std::vector<std::string> folder_roles_;                     // theirs
  std::vector<std::string> made_folders_;                     // folders Stage created
  std::vector<Staged> staged_;
  bool committed_ = false;
};

// Removes, under `dir` (recursively), the temporaries that killed runs of mocap left: names
// of OutputFiles' pattern whose process is gone (same host, PID not running) or, from
// other hosts, older than a day. Nothing else is touched. Returns how many were removed.
// Commit sweeps each folder it wrote to this way (not recursively).
int RemoveStaleTemporaries(const std::string& dir, bool recursive = true);

}  // namespace mocap
