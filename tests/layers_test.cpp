// The library's layers, as docs/design.md states them, checked on the sources: a file of a
// layer includes public headers only of its own layer or of those before it
// (curve → motion, scene → take → io, skeleton → fit → edit, clean → document, plot; io and
// skeleton know nothing of each other; plot includes
// none of edit, clean and document, and edit and clean not each other), and private headers
// (src/<layer>/*.h) only of its own layer; src/internal/ and the top-level status.h and
// check.h are shared by all. A header moved to
// the wrong place, or a new include across the layers, fails here with the file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::map<std::string, int>& Ranks() {
  static const std::map<std::string, int> ranks{
      {"curve", 0}, {"motion", 1}, {"scene", 1}, {"take", 2}, {"io", 3},      {"skeleton", 3},
      {"fit", 4},   {"edit", 5},   {"clean", 5}, {"plot", 6}, {"document", 6}};
  return ranks;
}

// Every file under `root` (headers and sources) with the layer its first folder names.
std::vector<std::pair<fs::path, std::string>> LayerFiles(const fs::path& root) {
  std::vector<std::pair<fs::path, std::string>> files;
  for (const auto& [layer, rank] : Ranks()) {
    (void)rank;
    const fs::path dir = root / layer;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      const std::string ext = e.path().extension().string();
      if (e.is_regular_file() && (ext == ".h" || ext == ".cpp"))
        files.emplace_back(e.path(), layer);
    }
  }
  return files;
}

TEST(Layers, NoIncludeGoesAgainstTheLayers) {
  const fs::path lib = fs::path(MOCAP_SOURCE_DIR) / "libmocap";
  std::vector<std::pair<fs::path, std::string>> files = LayerFiles(lib / "include" / "mocap");
  for (auto& f : LayerFiles(lib / "src")) files.push_back(std::move(f));
  ASSERT_GT(files.size(), 80u) << "the sources were not found under " << lib;
  const std::regex include(R"re(^\s*#\s*include\s+"(mocap/)?([a-z_]+)/[^"]+")re");
  const std::regex top_level(R"re(^\s*#\s*include\s+"mocap/[a-z_]+\.h")re");  // status.h, check.h
  int checked = 0;
  for (const auto& [path, layer] : files) {
    std::ifstream in(path);
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      std::smatch m;
      if (std::regex_search(line, top_level) || !std::regex_search(line, m, include)) continue;
      const bool is_public = m[1].matched;
      const std::string target = m[2];
      ++checked;
      if (!is_public) {
        EXPECT_TRUE(target == layer || target == "internal")
            << path.string() << ":" << number << ": the " << layer
            << " layer includes a private header of " << target << ": " << line;
        continue;
      }
      const auto rank = Ranks().find(target);
      ASSERT_NE(rank, Ranks().end())
          << path.string() << ":" << number << ": unknown layer " << target;
      const int from = Ranks().at(layer);
      // Siblings and the pictures: edit and clean know nothing of each other, and plot draws
      // takes and motions, never edits or cleanups (its camera and ranges are in scene/
      // and motion/).
      const bool apart =
          (layer == "plot" && (target == "edit" || target == "clean" || target == "document")) ||
          (layer == "document" && target == "plot") || (layer == "edit" && target == "clean") ||
          (layer == "clean" && target == "edit");
      EXPECT_FALSE(apart) << path.string() << ":" << number << ": the " << layer
                          << " layer includes " << target << ": " << line;
      EXPECT_TRUE(target == layer || rank->second < from)
          << path.string() << ":" << number << ": the " << layer << " layer includes " << target
          << ", which comes after it (or beside it): " << line;
    }
  }
  EXPECT_GT(checked, 150);
}

// Above the library: the viewer (tools/view) and the Python module (python/src) are no
// command line. No file of theirs reaches, through the project's own headers, CLI11 or a
// command's files (commands.h, main.cpp, command_*.cpp): they use the jobs the commands use
// (tools/mocap's shared headers) and the library. A file that does fails here with the
// chain of includes that gets there.
std::vector<fs::path> SourceFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".h" || ext == ".cpp")) files.push_back(e.path());
  }
  return files;
}

// The quoted includes of `file` that name a file of `dirs` (the first that has it).
std::vector<fs::path> OwnIncludes(const fs::path& file, const std::vector<fs::path>& dirs,
                                  bool* includes_cli) {
  static const std::regex quoted(R"re(^\s*#\s*include\s+"([^"]+)")re");
  static const std::regex cli(R"re(^\s*#\s*include\s+<CLI/)re");
  std::vector<fs::path> found;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, cli)) *includes_cli = true;
    if (!std::regex_search(line, m, quoted)) continue;
    for (const fs::path& dir : dirs) {
      if (fs::exists(dir / m[1].str())) {
        found.push_back(dir / m[1].str());
        break;
      }
    }
  }
  return found;
}

bool IsCommandFile(const fs::path& p) {
  const std::string name = p.filename().string();
  return name == "commands.h" || name == "main.cpp" || name.rfind("command_", 0) == 0;
}

TEST(Layers, TheViewerAndThePythonModuleReachNoCommandLine) {
  const fs::path root(MOCAP_SOURCE_DIR);
  const std::vector<fs::path> dirs = {root / "tools" / "view", root / "tools" / "mocap",
                                      root / "python" / "src"};
  int checked = 0;
  for (const fs::path& top : {root / "tools" / "view", root / "python" / "src"}) {
    for (const fs::path& start : SourceFiles(top)) {
      ++checked;
      // Depth-first over the project's headers, each path kept to print the chain.
      std::map<std::string, std::string> chain{{start.string(), start.filename().string()}};
      std::vector<fs::path> pending = {start};
      while (!pending.empty()) {
        const fs::path file = pending.back();
        pending.pop_back();
        bool cli = false;
        const std::vector<fs::path> next =
            OwnIncludes(file, {file.parent_path(), dirs[0], dirs[1], dirs[2]}, &cli);
        EXPECT_FALSE(cli) << chain[file.string()] << " includes CLI11";
        EXPECT_FALSE(IsCommandFile(file)) << chain[file.string()] << " is a command's file";
        for (const fs::path& n : next) {
          if (chain.count(n.string())) continue;
          chain[n.string()] = chain[file.string()] + " -> " + n.filename().string();
          pending.push_back(n);
        }
      }
    }
  }
  EXPECT_GT(checked, 30);  // the files were found
}

// Every public header is named by a test (tests/*.cpp, *.h, and the install test's consumer
// for mocap.h): a header no test includes is a concept no test holds to its word.
TEST(Layers, EveryPublicHeaderIsNamedByATest) {
  const fs::path root(MOCAP_SOURCE_DIR);
  std::string tests;
  for (const fs::path& dir : {root / "tests", root / "tests" / "consumer"}) {
    for (const fs::path& f : SourceFiles(dir)) {
      std::ifstream in(f);
      tests.append(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
  }
  const fs::path include = root / "libmocap" / "include";
  int headers = 0;
  for (const auto& e : fs::recursive_directory_iterator(include / "mocap")) {
    if (!e.is_regular_file() || e.path().extension() != ".h") continue;
    ++headers;
    const std::string name = fs::relative(e.path(), include).generic_string();
    // (the consumer includes it as an installed header, with angle brackets)
    EXPECT_TRUE(tests.find("#include \"" + name + "\"") != std::string::npos ||
                tests.find("#include <" + name + ">") != std::string::npos)
        << "no test includes " << name;
  }
  EXPECT_GT(headers, 60);
}

// mocap.h promises every installed header but plot/'s: each public header of the other
// layers is included there, so the install test compiles them all as installed.
TEST(Layers, TheUmbrellaHeaderIncludesEveryPublicHeaderButPlot) {
  const fs::path include = fs::path(MOCAP_SOURCE_DIR) / "libmocap" / "include";
  std::ifstream umbrella(include / "mocap" / "mocap.h");
  ASSERT_TRUE(umbrella.good()) << "no mocap.h under " << include;
  const std::string text((std::istreambuf_iterator<char>(umbrella)),
                         std::istreambuf_iterator<char>());
  int headers = 0;
  for (const auto& [path, layer] : LayerFiles(include / "mocap")) {
    if (layer == "plot" || path.extension() != ".h") continue;
    ++headers;
    const std::string name = fs::relative(path, include).generic_string();
    EXPECT_NE(text.find("#include \"" + name + "\""), std::string::npos)
        << "mocap.h does not include " << name;
  }
  EXPECT_GT(headers, 50);  // the headers were found
}

}  // namespace
