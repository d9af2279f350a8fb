#include "batch_takes.h"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <fstream>

#include "json_text.h"
#include "mocap/io/atomic_file.h"

namespace mocap::tool {
namespace {

namespace fs = std::filesystem;

fs::path AbsoluteNormal(const fs::path& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return (ec ? p : a).lexically_normal();
}

bool IsInside(const fs::path& p, const fs::path& dir) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(p, ec), b = fs::weakly_canonical(dir, ec);
  auto it = std::mismatch(b.begin(), b.end(), a.begin(), a.end());
  return it.first == b.end() || (std::next(it.first) == b.end() && it.first->empty());
}

// The deepest folder that holds all the paths (absolute, normal).
fs::path CommonFolder(const std::vector<fs::path>& paths) {
  fs::path common = paths.front().parent_path();
  for (const fs::path& p : paths) {
    const fs::path folder = p.parent_path();
    fs::path shared;
    for (auto a = common.begin(), b = folder.begin();
         a != common.end() && b != folder.end() && *a == *b; ++a, ++b) {
      shared /= *a;
    }
    common = shared;
  }
  return common;
}

// A summary an earlier batch wrote (batch_summary[.shard-I-of-N].csv with the summary's
// header): not a take, so a batch over an earlier batch's output folder reads only takes.
bool IsBatchSummary(const fs::path& p) {
  const std::string name = p.filename().string();
  if (name.rfind("batch_summary", 0) != 0) return false;
  std::ifstream in(p, std::ios::binary);
  std::string first;
  std::getline(in, first);
  return first.rfind("file,status,duration_s,", 0) == 0;
}

Result<std::vector<BatchTake>> ListFolder(const std::string& input, const std::string& output_dir) {
  std::vector<BatchTake> takes;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(
           input, fs::directory_options::skip_permission_denied, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const fs::path& p = it->path();
    if (it->is_directory() && IsInside(p, output_dir)) {
      it.disable_recursion_pending();  // never the outputs of an earlier run
      continue;
    }
    // A FIFO or device named like a take is listed, so that it fails alone and visibly.
    if (it->is_directory() || !IsTakeFile(p) || p.filename().string().front() == '.' ||
        IsBatchSummary(p))
      continue;
    takes.push_back(
        {p.string(), fs::relative(p, input).lexically_normal().string(), nlohmann::json::object()});
  }
  if (ec) return Status(ErrorCode::kIoError, input + ": cannot list the folder: " + ec.message());
  std::sort(takes.begin(), takes.end(),
            [](const BatchTake& a, const BatchTake& b) { return a.relative < b.relative; });
  return takes;
}

}  // namespace

bool IsTakeFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".c3d" || ext == ".trc" || ext == ".bvh" || ext == ".csv";
}

namespace {

// A JSON manifest: {"takes": [{"file": ..., "options": {...}} or "file", ...]}.
Result<std::vector<ManifestEntry>> ParseJsonManifest(const std::string& t,
                                                     const std::string& source) {
  if (const long at = JsonDepthExceededAt(t); at >= 0) {
    return Status(ErrorCode::kInvalidArgument,
                  fmt::format("{}: byte {}: nested deeper than {} levels; expected a manifest "
                              "{{\"takes\": [{{\"file\": ..., \"options\": {{...}}}}, ...]}}",
                              source, at, kMaxJsonDepth));
  }
  const nlohmann::json j = nlohmann::json::parse(t, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("takes") || !j["takes"].is_array()) {
    return Status(
        ErrorCode::kInvalidArgument,
        source + ": expected a manifest {\"takes\": [{\"file\": ..., \"options\": {...}}, ...]}");
  }
  std::vector<ManifestEntry> entries;
  for (size_t i = 0; i < j["takes"].size(); ++i) {
    const nlohmann::json& e = j["takes"][i];
    const std::string where = source + ": takes[" + std::to_string(i) + "]";
    if (e.is_string()) {
      entries.push_back({e.get<std::string>(), nlohmann::json::object()});
      continue;
    }
    if (!e.is_object() || !e.contains("file") || !e["file"].is_string()) {
      return Status(ErrorCode::kInvalidArgument,
                    where + ": expected {\"file\": \"...\"}, got " + JsonSnippet(e));
    }
    for (auto it = e.begin(); it != e.end(); ++it) {
      if (it.key() != "file" && it.key() != "options") {
        return Status(ErrorCode::kInvalidArgument, where + ": unknown field '" + it.key() + "'");
      }
    }
    entries.push_back({e["file"].get<std::string>(), e.value("options", nlohmann::json::object())});
  }
  return entries;
}

// A text manifest: one file a line. A UTF-8 byte order mark is not part of the first name;
// "#" after a space starts a comment.
std::vector<ManifestEntry> ParseTextManifest(const std::string& t) {
  std::vector<ManifestEntry> entries;
  size_t pos = t.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  while (pos <= t.size()) {
    const size_t end = std::min(t.find('\n', pos), t.size());
    std::string line = t.substr(pos, end - pos);
    pos = end + 1;
    for (size_t hash = line.find('#', 1); hash != std::string::npos;
         hash = line.find('#', hash + 1)) {
      if (line[hash - 1] == ' ' || line[hash - 1] == '\t') {
        line.erase(hash);
        break;
      }
    }
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t'))
      line.pop_back();
    const size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line[start] == '#') continue;
    entries.push_back({line.substr(start), nlohmann::json::object()});
  }
  return entries;
}

}  // namespace

Result<std::vector<ManifestEntry>> ParseManifest(const std::string& t, const std::string& source) {
  const size_t first = t.find_first_not_of(" \t\r\n");
  Result<std::vector<ManifestEntry>> entries = first != std::string::npos && t[first] == '{'
                                                   ? ParseJsonManifest(t, source)
                                                   : ParseTextManifest(t);
  if (!entries.ok()) return entries;
  for (size_t i = 0; i < entries->size(); ++i) {
    const std::string& file = (*entries)[i].file;
    if (file.empty() || file.find('\0') != std::string::npos) {
      return Status(ErrorCode::kInvalidArgument,
                    source + ": entry " + std::to_string(i) + ": not a file name");
    }
  }
  return entries;
}

Result<std::vector<BatchTake>> ListBatchTakes(const std::string& input,
                                              const std::string& output_dir) {
  std::error_code ec;
  if (fs::is_directory(input, ec)) return ListFolder(input, output_dir);
  Result<std::string> text = ReadFileToString(input);
  if (!text.ok()) return text.status();
  Result<std::vector<ManifestEntry>> entries = ParseManifest(*text, input);
  if (!entries.ok()) return entries.status();
  // Entries are relative to the manifest's folder ("day3.txt" alone: the current folder).
  const fs::path base = AbsoluteNormal(
      fs::path(input).parent_path().empty() ? fs::path(".") : fs::path(input).parent_path());
  std::vector<fs::path> paths;
  for (const ManifestEntry& e : *entries) {
    const fs::path p(e.file);
    paths.push_back(AbsoluteNormal(p.is_absolute() ? p : base / p));
  }
  if (paths.empty()) return std::vector<BatchTake>{};
  bool all_inside = true;
  for (const fs::path& p : paths) {
    const fs::path r = p.lexically_relative(base);
    all_inside = all_inside && !r.empty() && *r.begin() != "..";
  }
  const fs::path names_base = all_inside ? base : CommonFolder(paths);
  std::vector<BatchTake> takes;
  const fs::path folder = fs::path(input).parent_path();
  for (size_t i = 0; i < paths.size(); ++i) {
    const fs::path file((*entries)[i].file);
    const std::string read_path =
        file.is_absolute() || folder.empty() ? file.string() : (folder / file).string();
    takes.push_back(
        {read_path, paths[i].lexically_relative(names_base).string(), (*entries)[i].options});
  }
  return takes;
}

}  // namespace mocap::tool
