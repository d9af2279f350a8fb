// build/bin/mocap loads only what a command uses (tools/mocap/drawing.h): the commands that
// draw nothing never load OpenCV, the ones that draw open the drawing plugin, and a plugin
// that is missing or foreign stops a command before its work, with nothing written. Also the
// huge-page rule of tools/common/huge_pages.h: re-execute only for large input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../tools/common/huge_pages.h"
#include "tool_runner.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;
using testing::Mocap;
using testing::ScratchDirTest;
using testing::Shell;

const std::string kSample = MOCAP_SOURCE_DIR "/data/sample_take.csv";
const std::string kMocap = MOCAP_BIN_DIR "/mocap";

// The shared objects a run of `mocap ARGS` opened, as the dynamic loader reports them.
std::string LoadedLibraries(const std::string& args) {
  return Shell("LD_DEBUG=files " + kMocap + " " + args + " 2>&1 >/dev/null | grep 'file='").output;
}

TEST(DrawingPlugin, TheProgramDoesNotLinkOpenCvOrQt) {
  const testing::ToolRun ldd = Shell("ldd " + kMocap);
  ASSERT_EQ(ldd.exit_code, 0) << ldd.output;
  EXPECT_EQ(ldd.output.find("opencv"), std::string::npos) << ldd.output;
  EXPECT_EQ(ldd.output.find("Qt5"), std::string::npos) << ldd.output;
  EXPECT_EQ(ldd.output.find("gdal"), std::string::npos) << ldd.output;
}

TEST_F(ScratchDirTest, CommandsThatDrawNothingNeverLoadTheDrawing) {
  for (const std::string& args :
       {"info " + kSample, "fit " + kSample + " --marker RHAND -o " + dir_ + "/f.json",
        "clean " + kSample + " -o " + dir_ + "/c.csv", std::string("--help")}) {
    const std::string loaded = LoadedLibraries(args);
    EXPECT_NE(loaded.find("libtbb"), std::string::npos) << args << ": " << loaded;
    EXPECT_EQ(loaded.find("mocap_drawing"), std::string::npos) << args << ": " << loaded;
    EXPECT_EQ(loaded.find("opencv"), std::string::npos) << args << ": " << loaded;
  }
}

TEST_F(ScratchDirTest, CommandsThatDrawOpenThePlugin) {
  const std::string loaded =
      LoadedLibraries("clean " + kSample + " -o " + dir_ + "/c.csv --plots " + dir_ + "/p");
  EXPECT_NE(loaded.find("mocap_drawing.so"), std::string::npos) << loaded;
  EXPECT_NE(loaded.find("opencv_imgcodecs"), std::string::npos) << loaded;
  EXPECT_TRUE(fs::exists(dir_ + "/p/sample_take.html"));
  EXPECT_TRUE(fs::exists(dir_ + "/p/sample_take_gaps.png"));
}

// Every command that draws stops before its work when the plugin cannot load: exit 1, a
// message naming the plugin and why, and no output written (the cleaned take included).
TEST_F(ScratchDirTest, AMissingPluginStopsTheCommandAndWritesNothing) {
  const std::string missing = "MOCAP_DRAWING_PLUGIN=" + dir_ + "/none.so ";
  const std::string edits = Write("e.json", "[]");
  const std::string list = Write("takes.txt", kSample + "\n");
  const std::string commands[] = {
      "clean " + kSample + " -o " + dir_ + "/c.csv --plots " + dir_ + "/p",
      "edit " + kSample + " --edits " + edits + " -o " + dir_ + "/e.csv --plots " + dir_ + "/p",
      "plot " + kSample + " --out " + dir_ + "/p",
      "batch " + list + " -o " + dir_ + "/b --plots " + dir_ + "/p",
      "view " + kSample + " --script " + edits + " --screenshot " + dir_ + "/s.png",
  };
  for (const std::string& args : commands) {
    const testing::ToolRun run = Shell(missing + kMocap + " " + args + " 2>&1");
    EXPECT_EQ(run.exit_code, 1) << args << ": " << run.output;
    EXPECT_NE(run.output.find("the drawing part of mocap (pictures and the viewer) could not be "
                              "loaded: " +
                              fs::path(dir_ + "/none.so").lexically_normal().string()),
              std::string::npos)
        << args << ": " << run.output;
    for (const char* out : {"c.csv", "e.csv", "p", "b", "s.png"})
      EXPECT_FALSE(fs::exists(dir_ + "/" + out)) << args << ": " << out;
  }
}

TEST_F(ScratchDirTest, ARelativePluginPathIsTakenFromTheCurrentFolder) {
  // A bare name would be searched in the system's library path by dlopen.
  Write("text.so", "not a shared object\n");
  const testing::ToolRun run = Shell("cd " + dir_ + " && MOCAP_DRAWING_PLUGIN=text.so " + kMocap +
                                     " plot " + kSample + " --out p 2>&1");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find(fs::path(dir_ + "/text.so").lexically_normal().string()),
            std::string::npos)
      << run.output;
  EXPECT_EQ(run.output.find("cannot open shared object file"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(dir_ + "/p"));
}

TEST(DrawingPlugin, ThePluginExportsItsEntryAndNothingElse) {
  const testing::ToolRun nm =
      Shell("nm -D --defined-only " MOCAP_BIN_DIR "/../lib/mocap/mocap_drawing.so 2>&1");
  ASSERT_EQ(nm.exit_code, 0) << nm.output;
  int symbols = 0;
  std::istringstream lines(nm.output);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    ++symbols;
    EXPECT_NE(line.find(" mocap_drawing_api"), std::string::npos) << line;
  }
  EXPECT_EQ(symbols, 1) << nm.output;
}

TEST_F(ScratchDirTest, AForeignLibraryIsNotTakenForThePlugin) {
  // A shared object that loads but is no mocap plugin: the C library itself.
  const testing::ToolRun run =
      Shell("MOCAP_DRAWING_PLUGIN=$(ldd " + kMocap + " | awk '/libc.so/ {print $3}') " + kMocap +
            " plot " + kSample + " --out " + dir_ + "/p 2>&1");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("has no mocap_drawing_api (not a mocap drawing plugin)"),
            std::string::npos)
      << run.output;
  EXPECT_FALSE(fs::exists(dir_ + "/p"));
}

TEST_F(ScratchDirTest, HugePagesOnlyForLargeInput) {
  const std::string small = Write("small.csv", "x\n");
  const std::string large = dir_ + "/large.csv";
  {
    std::ofstream(large) << "";
    fs::resize_file(large, 3 << 20);
  }
  auto large_input = [](std::vector<std::string> words,
                        long long min_bytes = tool::kHugePageInputBytes) {
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    return tool::LargeInput(argv.data(), min_bytes);
  };
  EXPECT_FALSE(large_input({"mocap", "info", small}));
  EXPECT_FALSE(large_input({"mocap", "fit", small, "-o", dir_ + "/not_yet.json"}));
  EXPECT_FALSE(large_input({"mocap", "--help"}));
  EXPECT_TRUE(large_input({"mocap", "fit", large, "-o", dir_ + "/f.json"}));
  EXPECT_TRUE(large_input({"mocap", "clean", dir_, "-o", dir_ + "/out"}));  // a folder
  EXPECT_TRUE(large_input({"mocap", "batch", small, "-o", dir_ + "/b"}));
  // The files count together.
  EXPECT_FALSE(large_input({"mocap", small}, 3));
  EXPECT_TRUE(large_input({"mocap", small, small}, 3));
}

}  // namespace
}  // namespace mocap
