// build/bin/mocap loads only what a command uses (tools/mocap/drawing.h): the commands that
// draw nothing never load OpenCV, the ones that draw open the drawing plugin, and a plugin
// that is missing or foreign stops a command before its work, with nothing written. Also the
// huge-page rule of tools/common/huge_pages.h: re-execute only for large input.
#include <elf.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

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

#if defined(__x86_64__)
constexpr bool kX86_64 = true;
#else
constexpr bool kX86_64 = false;
#endif

const std::string kPlugin = MOCAP_BIN_DIR "/../lib/mocap/mocap_drawing.so";

// A copy of the plugin at `dir`/`name`, passed through `change` (its bytes); its path.
std::string PluginCopy(const std::string& dir, const std::string& name,
                       const std::function<void(std::string*)>& change) {
  std::ifstream in(kPlugin, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_GT(bytes.size(), sizeof(Elf64_Ehdr));
  change(&bytes);
  const std::string path = dir + "/" + name;
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// The file offset and size of the section `name` in an ELF file's bytes.
std::pair<size_t, size_t> Section(const std::string& elf, const std::string& name) {
  Elf64_Ehdr h;
  std::memcpy(&h, elf.data(), sizeof h);
  std::vector<Elf64_Shdr> sections(h.e_shnum);
  std::memcpy(sections.data(), elf.data() + h.e_shoff, h.e_shnum * sizeof(Elf64_Shdr));
  const char* names = elf.data() + sections[h.e_shstrndx].sh_offset;
  for (const Elf64_Shdr& s : sections) {
    if (name == names + s.sh_name) return {s.sh_offset, s.sh_size};
  }
  ADD_FAILURE() << "no section " << name;
  return {0, 0};
}

// Every command that draws, with the plugin at `plugin`, stops before its work: exit 1
// within a minute (never a signal, never a hang), a message naming the plugin and `reason`,
// and nothing written.
void ExpectTheDrawingCommandsRefuse(const std::string& dir, const std::string& plugin,
                                    const std::string& reason) {
  SCOPED_TRACE(plugin);
  fs::create_directories(dir + "/in");
  std::ofstream(dir + "/in/events.txt") << "key right\n";
  const std::string commands[] = {
      "plot " + kSample + " --out " + dir + "/p",
      "clean " + kSample + " -o " + dir + "/c.csv --plots " + dir + "/p",
      "view " + kSample + " --script " + dir + "/in/events.txt --screenshot " + dir + "/s.png -o " +
          dir + "/v.csv --save-edits " + dir + "/e.json",
  };
  for (const std::string& args : commands) {
    const testing::ToolRun run =
        Shell("MOCAP_DRAWING_PLUGIN=" + plugin + " timeout 60 " + kMocap + " " + args + " 2>&1");
    EXPECT_EQ(run.exit_code, 1) << args << ": " << run.output;
    EXPECT_NE(run.output.find("the drawing part of mocap (pictures and the viewer) could not be "
                              "loaded: " +
                              fs::path(plugin).lexically_normal().string()),
              std::string::npos)
        << args << ": " << run.output;
    EXPECT_NE(run.output.find(reason), std::string::npos) << args << ": " << run.output;
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename());
    std::vector<std::string> expected = {"in", fs::path(plugin).filename()};
    std::sort(left.begin(), left.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(left, expected) << args;
  }
}

// A truncated copy used to crash the commands with SIGBUS; a copy of another machine was
// "No such file or directory"; a FIFO blocked them forever. The file is checked first.
TEST_F(ScratchDirTest, APluginThatIsNoGoodLibraryIsRefusedBeforeItIsMapped) {
  if (!kX86_64) GTEST_SKIP() << "the patched headers are x86-64's";
  const auto truncated = [](std::string* b) { b->resize(b->size() / 2); };
  ExpectTheDrawingCommandsRefuse(dir_ + "/t", PluginCopy(dir_, "t/truncated.so", truncated),
                                 "run past the end of the file");
  const auto aarch64 = [](std::string* b) {
    const uint16_t machine = EM_AARCH64;
    std::memcpy(b->data() + offsetof(Elf64_Ehdr, e_machine), &machine, 2);
  };
  ExpectTheDrawingCommandsRefuse(dir_ + "/a", PluginCopy(dir_, "a/aarch64.so", aarch64),
                                 "is built for aarch64 (e_machine 183); this program is x86-64 "
                                 "(e_machine 62)");
  const auto elf32 = [](std::string* b) { (*b)[EI_CLASS] = ELFCLASS32; };
  ExpectTheDrawingCommandsRefuse(dir_ + "/c", PluginCopy(dir_, "c/elf32.so", elf32),
                                 "is a 32-bit (ELFCLASS32) ELF file; this program is 64-bit");
  const auto empty = [](std::string* b) { b->clear(); };
  ExpectTheDrawingCommandsRefuse(dir_ + "/e", PluginCopy(dir_, "e/empty.so", empty),
                                 "is 0 bytes, shorter than an ELF header (64 bytes)");
  fs::create_directories(dir_ + "/f");
  ASSERT_EQ(::mkfifo((dir_ + "/f/fifo.so").c_str(), 0600), 0);
  ExpectTheDrawingCommandsRefuse(dir_ + "/f", dir_ + "/f/fifo.so",
                                 "is a FIFO (named pipe), not a library");
}

// A library whose mocap_drawing_api is data, not a function: calling it was a SIGSEGV.
TEST_F(ScratchDirTest, AnEntryThatIsDataIsRefused) {
  fs::create_directories(dir_ + "/d");
  const std::string source =
      Write("data.cpp",
            "extern \"C\" __attribute__((visibility(\"default\"))) const int "
            "mocap_drawing_api[4] = {1, 2, 3, 4};\n");
  const testing::ToolRun cc =
      Shell("c++ -shared -fPIC -o " + dir_ + "/d/data.so " + source + " 2>&1");
  if (cc.exit_code != 0) GTEST_SKIP() << "no C++ compiler to build the library: " << cc.output;
  ExpectTheDrawingCommandsRefuse(dir_ + "/d", dir_ + "/d/data.so",
                                 "exports mocap_drawing_api as data (symbol type 1), not as a "
                                 "function");
}

// Files whose headers are sound but whose relocations are not crash the loader or trip its
// assertions (which used to end the command, with nothing said or the loader's words): that
// happens in a child process now, and the command says so.
TEST_F(ScratchDirTest, APluginThatCrashesTheLoaderStopsOnlyTheChild) {
  if (!kX86_64) GTEST_SKIP() << "the patched headers are x86-64's";
  const auto wild = [](std::string* b) {  // every relocation writes far outside the library
    const auto [offset, size] = Section(*b, ".rela.dyn");
    for (size_t at = offset; at + sizeof(Elf64_Rela) <= offset + size; at += sizeof(Elf64_Rela)) {
      const Elf64_Rela r{0x7fff0000 + at, ELF64_R_INFO(0, R_X86_64_RELATIVE), 0};
      std::memcpy(b->data() + at, &r, sizeof r);
    }
  };
  // Under AddressSanitizer its runtime catches the child's SIGSEGV, reports it and exits 1;
  // the command still stops with the child's words.
  ExpectTheDrawingCommandsRefuse(
      dir_ + "/w", PluginCopy(dir_, "w/wild.so", wild),
      testing::kUnderAddressSanitizer
          ? "AddressSanitizer: SEGV"
          : "loading it crashed the loader with SIGSEGV (Segmentation fault)");
  const auto garbage = [](std::string* b) {
    const auto [offset, size] = Section(*b, ".rela.dyn");
    for (size_t i = offset; i < offset + size; ++i) (*b)[i] = static_cast<char>(0x5a ^ (i * 131));
  };
  ExpectTheDrawingCommandsRefuse(dir_ + "/g", PluginCopy(dir_, "g/garbage.so", garbage),
                                 "Inconsistency detected by ld.so");
}

// Bytes flipped across the file: each run exits 0 (the flip was harmless) or 1 with the
// plugin named and nothing written; never a signal or a hang.
TEST_F(ScratchDirTest, BitFlipsInThePluginNeverCrashTheCommand) {
  const size_t size = fs::file_size(kPlugin);
  for (int i = 0; i < 12; ++i) {
    const size_t at = 16 + (size - 32) * i / 12 + i * 7;
    const std::string sub = dir_ + "/flip" + std::to_string(i);
    fs::create_directories(sub);
    const std::string plugin = PluginCopy(sub, "flipped.so", [at](std::string* b) {
      for (size_t j = at; j < at + 8 && j < b->size(); ++j) (*b)[j] = static_cast<char>(~(*b)[j]);
    });
    const testing::ToolRun run = Shell("MOCAP_DRAWING_PLUGIN=" + plugin + " timeout 60 " + kMocap +
                                       " plot " + kSample + " --out " + sub + "/p 2>&1");
    EXPECT_TRUE(run.exit_code == 0 || run.exit_code == 1) << at << ": " << run.output;
    if (run.exit_code == 1) {
      EXPECT_NE(run.output.find(fs::path(plugin).lexically_normal().string()), std::string::npos)
          << at << ": " << run.output;
      EXPECT_FALSE(fs::exists(sub + "/p")) << at;
    }
  }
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
