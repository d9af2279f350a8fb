// The takes of a batch (`mocap batch INPUT`): a folder searched recursively, or a manifest
// (JSON {"takes": [{"file": ..., "options": {...}}]} or a text file with one path per
// line), and where each take's outputs go inside OUTDIR.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mocap/status.h"

namespace mocap::tool {

struct ManifestEntry {
  std::string file;  // as written in the manifest
  nlohmann::json options = nlohmann::json::object();
};

// The entries of a manifest's text; `source` names it in messages. Nesting deeper than
// kMaxJsonDepth, numbers out of range and every other malformation are errors, never a crash.
Result<std::vector<ManifestEntry>> ParseManifest(const std::string& text,
                                                 const std::string& source);

struct BatchTake {
  std::string input;     // the path to read
  std::string relative;  // its name inside OUTDIR: relative, normal, never ".." or absolute
  nlohmann::json options = nlohmann::json::object();  // the manifest's per-take options
};

// Whether the name ends with .c3d, .trc, .bvh or .csv (any case).
bool IsTakeFile(const std::filesystem::path& p);

// The takes in a stable order. Names inside OUTDIR: a folder's takes keep their path below
// the folder; a manifest's keep their path below the manifest's folder when all of them lie
// there, else below the deepest folder they all share. A folder's search skips OUTDIR and
// hidden files.
Result<std::vector<BatchTake>> ListBatchTakes(const std::string& input,
                                              const std::string& output_dir);

}  // namespace mocap::tool
