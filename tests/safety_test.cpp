// Nothing lost, nothing crashes: every way a user found to lose a take or crash the program,
// run as the user ran it. Each case asserts the exit code, that the message names the file
// and the problem, that every file in the test's folder is byte-identical afterwards, and
// that no file appeared anywhere in it that the case did not ask for.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "capture_data.h"
#include "file_util.h"
#include "tool_runner.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;
using testing::Mocap;
using testing::Shell;
using testing::ToolRun;

using testing::FolderSnapshot;
using testing::FolderTree;
using testing::ReadBytes;
using testing::WriteBytes;

// The entries that differ: new, gone or changed (names only).
std::string Differences(const FolderTree& before, const FolderTree& after) {
  std::string out;
  for (const auto& [name, bytes] : after) {
    auto it = before.find(name);
    if (it == before.end())
      out += "new: " + name + "\n";
    else if (it->second != bytes)
      out += "changed: " + name + "\n";
  }
  for (const auto& [name, bytes] : before) {
    if (after.count(name) == 0) out += "gone: " + name + "\n";
  }
  return out;
}

class SafetyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("safety_test_" + std::to_string(::getpid()) + "_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    take_ = (dir_ / "t.csv").string();
    fs::copy_file(MOCAP_SOURCE_DIR "/data/sample_take.csv", take_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  // Runs `mocap ARGS` in the test's folder.
  ToolRun Run(const std::string& args) {
    return Shell("cd " + dir_.string() + " && " MOCAP_BIN_DIR "/mocap " + args + " 2>&1");
  }
  // A refusal: the exit code, the message's parts, and the folder exactly as it was.
  void ExpectRefused(const std::string& args, int code,
                     const std::vector<std::string>& message_parts) {
    const FolderTree before = FolderSnapshot(dir_);
    const ToolRun r = Run(args);
    EXPECT_EQ(r.exit_code, code) << args << "\n" << r.output;
    for (const std::string& part : message_parts)
      EXPECT_NE(r.output.find(part), std::string::npos) << args << ": no '" << part << "' in\n"
                                                        << r.output;
    EXPECT_EQ(Differences(before, FolderSnapshot(dir_)), "") << args;
  }

  fs::path dir_;
  std::string take_;
};

// --- Outputs never touch inputs ------------------------------------------------------------

TEST_F(SafetyTest, BatchManifestNamedWithoutAFolderWritesInsideOutdir) {
  // cd manifests && mocap batch day3.txt -o ../cleaned, the entry ../raw/day3/t1.csv: the
  // cleaned take went over the raw one.
  fs::create_directories(dir_ / "raw/day3");
  fs::copy_file(take_, dir_ / "raw/day3/t1.csv");
  WriteBytes(dir_ / "manifests/day3.txt", "../raw/day3/t1.csv\n");
  const std::string raw = ReadBytes(dir_ / "raw/day3/t1.csv");
  const ToolRun r = Shell("cd " + (dir_ / "manifests").string() +
                          " && " MOCAP_BIN_DIR "/mocap batch day3.txt -o ../cleaned -q 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ReadBytes(dir_ / "raw/day3/t1.csv"), raw);
  EXPECT_TRUE(fs::exists(dir_ / "cleaned/t1.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "cleaned/t1.csv.report.json"));
  for (const auto& [name, bytes] : FolderSnapshot(dir_)) {
    const bool expected = name.rfind("cleaned", 0) == 0 || name.rfind("raw", 0) == 0 ||
                          name.rfind("manifests", 0) == 0 || name == "t.csv";
    EXPECT_TRUE(expected) << "written outside the output folder: " << name;
  }
}

TEST_F(SafetyTest, BatchAbsoluteEntriesStayInsideOutdir) {
  // An absolute entry was mapped to OUTDIR/../../../../etc/passwd.
  fs::create_directories(dir_ / "elsewhere");
  fs::copy_file(take_, dir_ / "elsewhere/a.csv");
  WriteBytes(dir_ / "list.txt", (dir_ / "elsewhere/a.csv").string() + "\n/etc/passwd\n");
  const std::string passwd = ReadBytes("/etc/passwd");
  const FolderTree before = FolderSnapshot(dir_);
  const ToolRun r = Run("batch list.txt -o out -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;  // /etc/passwd is not a take: that take fails alone
  EXPECT_NE(r.output.find("/etc/passwd"), std::string::npos) << r.output;
  EXPECT_EQ(ReadBytes("/etc/passwd"), passwd);
  const FolderTree after = FolderSnapshot(dir_);
  for (const auto& [name, bytes] : after) {
    if (before.count(name) == 0)
      EXPECT_EQ(name.rfind("out", 0), 0u) << "written outside the output folder: " << name;
  }
  // The takes are named below the deepest folder they share: "/" here.
  EXPECT_TRUE(fs::exists(dir_ / "out" / fs::path(dir_ / "elsewhere/a.csv").relative_path()));
}

TEST_F(SafetyTest, BatchIntoItsOwnInputFolderIsRefused) {
  fs::create_directories(dir_ / "in");
  fs::copy_file(take_, dir_ / "in/a.csv");
  ExpectRefused("batch in -o in", 2, {"-o in is the input folder", "replace the raw ones"});
  ExpectRefused("batch in -o in/.", 2, {"is the input folder"});
}

TEST_F(SafetyTest, BatchIntoAFolderInsideItsInputIsFine) {
  // The search never enters OUTDIR, so its outputs cannot collide with the inputs.
  fs::create_directories(dir_ / "in");
  fs::copy_file(take_, dir_ / "in/a.csv");
  const std::string raw = ReadBytes(dir_ / "in/a.csv");
  ToolRun r = Run("batch in -o in/cleaned -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ReadBytes(dir_ / "in/a.csv"), raw);
  EXPECT_TRUE(fs::exists(dir_ / "in/cleaned/a.csv"));
  r = Run("batch in -o in/cleaned");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 skipped"), std::string::npos) << r.output;
  EXPECT_EQ(ReadBytes(dir_ / "in/a.csv"), raw);
}

TEST_F(SafetyTest, BatchManifestOutputsThatAreInputsAreRefused) {
  // A manifest naming a take inside OUTDIR under the name its output would get.
  fs::create_directories(dir_ / "cleaned");
  fs::copy_file(take_, dir_ / "cleaned/a.csv");
  WriteBytes(dir_ / "cleaned/list.txt", "a.csv\n");
  ExpectRefused("batch cleaned/list.txt -o cleaned", 2,
                {"cleaned/a.csv", "is the input take", "never writes over its inputs"});
}

TEST_F(SafetyTest, BatchGivenATakeIsAUsageError) {
  ExpectRefused("batch t.csv", 2,
                {"t.csv is a take", "folder of takes or a manifest", "mocap clean t.csv"});
  ExpectRefused("batch absent_folder -o out", 2,
                {"absent_folder", "expected a folder of takes or a manifest"});
}

TEST_F(SafetyTest, NoCommandWritesOverItsInput) {
  WriteBytes(dir_ / "e.json", "{\"edits\": []}\n");
  const std::string never = "never writes over its inputs";
  ExpectRefused("fit t.csv -o t.csv", 2, {"-o t.csv is the input take t.csv", never});
  ExpectRefused("fit t.csv -o f.json --resampled t.csv", 2,
                {"--resampled t.csv is the input take", never});
  ExpectRefused("clean t.csv -o t.csv", 2, {"-o t.csv is the input take t.csv", never});
  ExpectRefused("clean t.csv -o c.csv --report t.csv", 2,
                {"--report t.csv is the input take", never});
  ExpectRefused("edit t.csv --edits e.json -o o.csv --report e.json", 2,
                {"--report e.json is the edit list e.json", never});
  ExpectRefused("edit t.csv --edits e.json -o e.json", 2, {"-o e.json is the edit list", never});
  ExpectRefused("resample t.csv -o t.csv", 2, {"-o t.csv is the input take", never});
  ExpectRefused("convert t.csv t.csv", 2, {"the output t.csv is the input take t.csv", never});
  // Through links: a symbolic link, a hard link, a path with "..".
  fs::create_symlink("t.csv", dir_ / "link.csv");
  fs::create_hard_link(take_, dir_ / "hard.csv");
  fs::create_directories(dir_ / "sub");
  ExpectRefused("convert t.csv link.csv", 2,
                {"the output link.csv is the input take t.csv", never});
  ExpectRefused("clean t.csv -o hard.csv", 2, {"-o hard.csv is the input take t.csv", never});
  ExpectRefused("clean t.csv -o sub/../t.csv", 2, {"is the input take t.csv", never});
  // A settings file is an input too.
  WriteBytes(dir_ / "cfg.json", "{\"max_gap_s\": 0.2}\n");
  ExpectRefused("clean t.csv -o c.csv --config cfg.json --report cfg.json", 2,
                {"--report cfg.json is the --config file cfg.json", never});
}

TEST_F(SafetyTest, ConvertOfARealC3dOverItselfIsRefused) {
  MOCAP_NEED_CAPTURE_DATA();
  fs::copy_file(testing::CapturePath("btk_Gait.c3d"), dir_ / "x.c3d");
  ExpectRefused("convert x.c3d x.c3d", 2, {"the output x.c3d is the input take x.c3d"});
}

TEST_F(SafetyTest, TwoOutputsCannotShareAPath) {
  ExpectRefused("clean t.csv -o c.csv --report c.csv", 2, {"--report c.csv is also -o c.csv"});
  ExpectRefused("fit t.csv -o f.json --resampled ./f.json", 2, {"is also -o f.json"});
}

TEST_F(SafetyTest, OnlyRegularFilesAreReplaced) {
  // A FIFO, a device and a folder at an output path are refused and left as they are.
  ASSERT_EQ(::mkfifo((dir_ / "pipe.json").c_str(), 0644), 0);
  ExpectRefused("clean t.csv -o c.csv --report pipe.json", 2,
                {"--report pipe.json is a FIFO", "only regular files"});
  fs::create_directories(dir_ / "folder.csv");
  ExpectRefused("convert t.csv folder.csv", 2, {"folder.csv is a folder"});
  if (::geteuid() == 0) {  // a copy of /dev/null: only root may make one
    ASSERT_EQ(::mknod((dir_ / "null.json").c_str(), S_IFCHR | 0666, ::makedev(1, 3)), 0);
    ExpectRefused("clean t.csv -o c.csv --report null.json", 2, {"--report null.json is a device"});
    struct stat st {};
    ASSERT_EQ(::stat((dir_ / "null.json").c_str(), &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
  }
}

TEST_F(SafetyTest, ASymbolicLinkIsFollowedNeverReplaced) {
  WriteBytes(dir_ / "target.csv", "old\n");
  fs::create_symlink("target.csv", dir_ / "link.csv");
  const ToolRun r = Run("convert t.csv link.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  EXPECT_EQ(ReadBytes(dir_ / "target.csv"),
            ReadBytes(take_));  // the same layout written back exactly
}

TEST_F(SafetyTest, AFailedRunLeavesNothingNew) {
  // Each second output points where it cannot go: the first is not written either.
  ExpectRefused("clean t.csv -o c.csv --report missing/r.json", 1,
                {"--report missing/r.json", "the folder missing does not exist"});
  ExpectRefused("fit t.csv -o f.json --resampled missing/x.csv", 1,
                {"--resampled missing/x.csv", "does not exist"});
  WriteBytes(dir_ / "a_file", "");
  ExpectRefused("clean t.csv -o c.csv --plots a_file/pictures", 1,
                {"--plots a_file/pictures", "is not a folder"});
  WriteBytes(dir_ / "e.json", "{\"edits\": []}\n");
  ExpectRefused("edit t.csv --edits e.json -o o.csv --report missing/r.json", 1,
                {"--report missing/r.json"});
  // A failure after the work: the edit refers to a marker the take lacks.
  WriteBytes(dir_ / "bad.json",
             "{\"edits\": [{\"op\": \"velocity\", \"markers\": [\"NOPE\"], \"range_s\": [1, 2], "
             "\"time_s\": 1.5, \"delta_mm_per_s\": 1}]}\n");
  ExpectRefused("edit t.csv --edits bad.json -o o.csv --report r.json --plots pics", 1,
                {"no marker named 'NOPE'"});
}

TEST_F(SafetyTest, TheTemporarySweepRemovesOnlyItsOwnLeftovers) {
  fs::create_directories(dir_ / "in");
  fs::copy_file(take_, dir_ / "in/a.csv");
  char host[256] = {};
  ::gethostname(host, sizeof(host) - 1);
  std::string h = host;
  for (char& c : h) c = c == '.' ? '_' : c;
  WriteBytes(dir_ / "out/.notes.tmp-zzzzzz", "a user's own notes\n");
  WriteBytes(dir_ / "out/.mocap-tmp.zzz", "not our pattern\n");
  // A killed run's leftover (a PID that is not running) and a live run's (this test's PID).
  const std::string dead = ".mocap-tmp." + h + ".2147483646.a.csv.Ab12Cd";
  const std::string live = ".mocap-tmp." + h + "." + std::to_string(::getpid()) + ".a.csv.Ef34Gh";
  WriteBytes(dir_ / "out" / dead, "partial\n");
  WriteBytes(dir_ / "out" / live, "being written\n");
  const ToolRun r = Run("batch in -o out -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ReadBytes(dir_ / "out/.notes.tmp-zzzzzz"), "a user's own notes\n");
  EXPECT_TRUE(fs::exists(dir_ / "out/.mocap-tmp.zzz"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / live));
  EXPECT_FALSE(fs::exists(dir_ / "out" / dead));
  // A single command sweeps the folder it wrote to, the same way.
  WriteBytes(dir_ / "single" / dead, "partial\n");
  WriteBytes(dir_ / "single/.notes.tmp-zzzzzz", "a user's own notes\n");
  const ToolRun c = Run("clean t.csv -o single/c.csv -q");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_FALSE(fs::exists(dir_ / "single" / dead));
  EXPECT_TRUE(fs::exists(dir_ / "single/.notes.tmp-zzzzzz"));
}

TEST_F(SafetyTest, BatchNeverReplacesAFileItDidNotMake) {
  // OUTDIR inside the input folder, holding a raw take of its own with the name a cleaned
  // take would get: refused, both raw takes untouched.
  fs::create_directories(dir_ / "shoot/day1");
  fs::copy_file(take_, dir_ / "shoot/a.csv");
  WriteBytes(dir_ / "shoot/day1/a.csv", ReadBytes(MOCAP_SOURCE_DIR "/data/sample_take_truth.csv"));
  ExpectRefused("batch shoot -o shoot/day1", 2,
                {"shoot/day1/a.csv exists and was not made by mocap batch from shoot/a.csv"});
  // Its own earlier outputs it replaces (--force), wherever it was run from.
  ToolRun r = Run("batch shoot -o out -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = Shell("cd " + (dir_ / "shoot").string() +
            " && " MOCAP_BIN_DIR "/mocap batch . -o ../out -q --force 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST_F(SafetyTest, BatchOverAnEarlierBatchsOutputReadsOnlyTakes) {
  // Run on its own output folder: the earlier summary is not taken for a take.
  fs::create_directories(dir_ / "in");
  fs::copy_file(take_, dir_ / "in/a.csv");
  ASSERT_EQ(Run("batch in -o out -q").exit_code, 0);
  const ToolRun r = Run("batch out -o out2 -q");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(ReadBytes(dir_ / "out2/batch_summary.json"))["cleaned"], 1);
}

TEST_F(SafetyTest, BatchManifestEntriesMayNotShareAnOutput) {
  fs::create_directories(dir_ / "x");
  fs::copy_file(take_, dir_ / "x/t.csv");
  WriteBytes(dir_ / "twice.txt", "t.csv\nt.csv\n");
  ExpectRefused("batch twice.txt -o out", 2, {"t.csv is listed twice"});
  WriteBytes(dir_ / "clash.txt", "t.csv\nx/../t.csv\n");
  ExpectRefused("batch clash.txt -o out", 2, {"is listed twice"});
}

TEST_F(SafetyTest, OddEntriesOfAFolderOrATextManifestAreNamedNotLost) {
  // A FIFO named like a take fails alone, in the summary; a text manifest's BOM and trailing
  // comments are not part of the names.
  fs::create_directories(dir_ / "in");
  fs::copy_file(take_, dir_ / "in/a.csv");
  ASSERT_EQ(::mkfifo((dir_ / "in/pipe.csv").c_str(), 0644), 0);
  ToolRun r = Run("batch in -o out -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("pipe.csv is a FIFO (named pipe), not a file"), std::string::npos)
      << r.output;
  EXPECT_NE(ReadBytes(dir_ / "out/batch_summary.csv").find("in/pipe.csv,failed"),
            std::string::npos);
  WriteBytes(dir_ / "list.txt", "\xEF\xBB\xBFin/a.csv   # the first take\n");
  r = Run("batch list.txt -o out2 -q");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "out2/in/a.csv"));  // named below the manifest's folder
}

TEST_F(SafetyTest, APictureFolderCannotBeAnOutputFile) {
  ExpectRefused("clean t.csv -o X.csv --plots X.csv", 2, {"--plots X.csv is also -o X.csv"});
  fs::create_directories(dir_ / "shoot");
  fs::copy_file(take_, dir_ / "shoot/a.csv");
  ExpectRefused("batch shoot -o O --plots O", 2,
                {"a folder of pictures cannot be an output file too"});
  ExpectRefused("batch shoot -o O --plots shoot", 2, {"shoot/a.csv", "exists and is not a folder"});
}

TEST_F(SafetyTest, ALinkToAFileNotMadeYetIsFollowed) {
  fs::create_symlink("later.csv", dir_ / "link.csv");
  const ToolRun r = Run("convert t.csv link.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  EXPECT_EQ(ReadBytes(dir_ / "later.csv"), ReadBytes(take_));
}

TEST_F(SafetyTest, ATakeWhoseNamesTheFileSystemCannotHoldFailsAlone) {
  fs::create_directories(dir_ / "in");
  fs::copy_file(take_, dir_ / "in/a.csv");
  const std::string long_name = std::string(250, 'L') + ".csv";
  fs::copy_file(take_, dir_ / "in" / long_name);
  for (int run = 0; run < 2; ++run) {  // and again: the batch is not stuck
    const ToolRun r = Run("batch in -o out -q");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("longer than a file name may be (255 bytes)"), std::string::npos)
        << r.output;
    EXPECT_TRUE(fs::exists(dir_ / "out/a.csv"));
    EXPECT_FALSE(fs::exists(dir_ / "out" / long_name));
  }
}

TEST_F(SafetyTest, MarkersWhoseNamesClashInFileNamesKeepTheirOwnPictures) {
  std::string text = ReadBytes(take_);
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"LASI_", "A/B_"}, {"RASI_", "A:B_"}, {"TOOL_", "A_B_"}}) {
    for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at))
      text.replace(at, from.size(), to);
  }
  WriteBytes(dir_ / "clash.csv", text);
  const ToolRun r = Run("plot clash.csv --out pics --marker A/B --marker A:B --marker A_B");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "pics/clash_A_B_path.png"));
  EXPECT_TRUE(fs::exists(dir_ / "pics/clash_A_B_2_path.png"));
  EXPECT_TRUE(fs::exists(dir_ / "pics/clash_A_B_3_path.png"));
}

// --- No input crashes the program --------------------------------------------------------

// The sample take with the TOOL marker renamed "T\xE9OL": a Latin-1 byte, not UTF-8.
std::string Latin1Take(const std::string& sample) {
  std::string text = sample;
  for (size_t at = text.find("TOOL_"); at != std::string::npos; at = text.find("TOOL_", at))
    text.replace(at, 5, "T\xE9OL_");
  return text;
}

TEST_F(SafetyTest, LabelsThatAreNotUtf8AreKeptAndTranscodedForJson) {
  WriteBytes(dir_ / "latin.csv", Latin1Take(ReadBytes(take_)));
  ToolRun r = Shell("cd " + dir_.string() + " && " MOCAP_BIN_DIR "/mocap info --json latin.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json info = nlohmann::json::parse(r.output);
  EXPECT_EQ(info["markers"][3]["name"], "T\xC3\xA9OL");  // é as UTF-8
  r = Run("fit latin.csv -o f.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(ReadBytes(dir_ / "f.json"))["markers"][3]["name"], "T\xC3\xA9OL");
  r = Run("clean latin.csv -o c.csv --report r.json --plots pics -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(ReadBytes(dir_ / "r.json"))["markers"][3]["name"], "T\xC3\xA9OL");
  EXPECT_NE(ReadBytes(dir_ / "c.csv").find("T\xE9OL_x"),
            std::string::npos);  // the bytes written back as read
  EXPECT_NE(ReadBytes(dir_ / "pics/latin.html").find("T\xC3\xA9OL"), std::string::npos);
  // A batch with such a take finishes and writes its summary.
  fs::create_directories(dir_ / "in");
  fs::copy_file(dir_ / "latin.csv", dir_ / "in/latin.csv");
  fs::copy_file(take_, dir_ / "in/plain.csv");
  r = Run("batch in -o out -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json summary = nlohmann::json::parse(ReadBytes(dir_ / "out/batch_summary.json"));
  EXPECT_EQ(summary["cleaned"], 2);
}

// The sample take with one coordinate of TOOL at frame 500 replaced.
std::string WithCoordinate(const std::string& sample, const std::string& value) {
  std::istringstream in(sample);
  std::string line, out;
  int row = -1;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#' && line.rfind("frame", 0) != 0 && ++row == 500) {
      size_t at = 0;
      for (int comma = 0; comma < 11; ++comma) at = line.find(',', at) + 1;
      line = line.substr(0, at) + value + line.substr(line.find(',', at));
    }
    out += line + "\n";
  }
  return out;
}

TEST_F(SafetyTest, AWildCoordinateIsNeverAnAllocation) {
  // 1e12 mm: data (resample keeps it, clean removes it as a spike), within 2 GB of memory.
  WriteBytes(dir_ / "big.csv", WithCoordinate(ReadBytes(take_), "1e12"));
  // A cap on the address space shows that no allocation runs away (none under ASan).
  const std::string limit = testing::AddressSpaceCap(2000000);
  ToolRun r = Shell("cd " + dir_.string() + " && " + limit +
                    MOCAP_BIN_DIR "/mocap resample big.csv -o big_out.csv 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = Shell("cd " + dir_.string() + " && " + limit +
            MOCAP_BIN_DIR "/mocap clean big.csv -o big_clean.csv --report big.json -q 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json report = nlohmann::json::parse(ReadBytes(dir_ / "big.json"));
  const nlohmann::json outliers = report["markers"][3]["outlier_frames"];
  EXPECT_NE(std::find(outliers.begin(), outliers.end(), 500), outliers.end()) << outliers.dump();
  // 1e308 mm: an error naming the marker and the frame.
  WriteBytes(dir_ / "huge.csv", WithCoordinate(ReadBytes(take_), "1e308"));
  ExpectRefused("resample huge.csv -o huge_out.csv", 1,
                {"huge.csv: marker 'TOOL', frame 500: coordinate 1e+308 mm is beyond"});
}

TEST_F(SafetyTest, AbsurdRatesAreErrorsInAFewWords) {
  ExpectRefused("clean t.csv -o c.csv --rate 1e7", 2,
                {"--rate: '1e7' is not a frame rate from 0.001 to 1000000 Hz"});
  ExpectRefused("resample t.csv -o c.csv --rate 1e9", 2, {"--rate: '1e9' is not a frame rate"});
  WriteBytes(dir_ / "cfg.json", "{\"rate_hz\": 1e9}\n");
  ExpectRefused("clean t.csv -o c.csv --config cfg.json", 2,
                {"cfg.json: 'rate_hz' is 1e+09", "from 0.001 to 1e+06 Hz"});
  fs::create_directories(dir_ / "in");
  fs::copy_file(take_, dir_ / "in/a.csv");
  ExpectRefused("batch in -o out --config cfg.json", 2, {"cfg.json: 'rate_hz' is 1e+09"});
  WriteBytes(dir_ / "cfg.json", "{\"max_spike_rows\": 2.5}\n");
  ExpectRefused("clean t.csv -o c.csv --config cfg.json", 2,
                {"cfg.json: 'max_spike_rows' is 2.5; expected a whole number of rows from 0 (any "
                 "run) to 1000"});
  WriteBytes(dir_ / "cfg.json", "{\"max_spike_rows\": 1e300}\n");
  ExpectRefused("clean t.csv -o c.csv --config cfg.json", 2,
                {"cfg.json: 'max_spike_rows' is 1e+300"});
  // Range errors print readable numbers, never DBL_MAX's 309 digits.
  const ToolRun r = Run("clean t.csv -o c.csv --tolerance-mm -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--tolerance-mm: '-1' is not a finite number >= 0"), std::string::npos)
      << r.output;
  EXPECT_LT(r.output.size(), 200u) << r.output;
}

TEST_F(SafetyTest, NanAndInfiniteFlagValuesAreUsageErrors) {
  for (const std::string& flags :
       {"--tolerance-mm nan", "--max-gap-s inf", "--rate nan", "--tolerance-mm -nan"}) {
    ExpectRefused("clean t.csv -o c.csv " + flags, 2, {"is not a"});
  }
  ExpectRefused("fit t.csv -o f.json --tolerance-mm nan", 2, {"'nan' is not a finite number >= 0"});
  ExpectRefused("plot t.csv --out pics --time nan", 2, {"'nan' is not a finite number"});
  ExpectRefused("plot t.csv --out pics --azimuth inf", 2, {"'inf' is not a finite number"});
}

TEST_F(SafetyTest, HostileEditListsAreErrors) {
  WriteBytes(dir_ / "e400.json",
             "{\"edits\": [{\"op\": \"time_scale\", \"range_s\": [1, 2], \"factor\": 1e400}]}\n");
  ExpectRefused("edit t.csv --edits e400.json -o o.csv", 1,
                {"e400.json", "number overflow parsing '1e400'"});
  WriteBytes(dir_ / "deep.json",
             "{\"edits\": " + std::string(100000, '[') + std::string(100000, ']') + "}\n");
  ExpectRefused("edit t.csv --edits deep.json -o o.csv", 1,
                {"deep.json: byte", "nested deeper than 64 levels"});
  ExpectRefused("plot t.csv --out pics --edits deep.json", 1, {"nested deeper than 64 levels"});
  WriteBytes(dir_ / "manifest.json",
             "{\"takes\": " + std::string(100000, '[') + std::string(100000, ']') + "}\n");
  ExpectRefused("batch manifest.json -o out", 2,
                {"manifest.json: byte", "nested deeper than 64 levels"});
  WriteBytes(dir_ / "cfg.json", std::string(100000, '[') + std::string(100000, ']'));
  ExpectRefused("clean t.csv -o c.csv --config cfg.json", 2, {"cfg.json: byte", "nested deeper"});
  // A huge value in an error message is cut, not dumped whole.
  WriteBytes(dir_ / "long.json", "{\"edits\": [{\"op\": \"velocity\", \"range_s\": [" +
                                     std::string(5000, '1') + "]}]}\n");
  const ToolRun r = Run("edit t.csv --edits long.json -o o.csv");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_LT(r.output.size(), 400u) << r.output.size();
}

TEST_F(SafetyTest, HugeMovesRatesAndGapsAreBoundedOrRefused) {
  // A 1e300 mm move or target would need unbounded memory: refused at the edit list.
  WriteBytes(
      dir_ / "move.json",
      "{\"edits\": [{\"op\": \"spatial_translate\", \"time_s\": 2, \"delta_mm\": [1e300, 0, 0], "
      "\"range_s\": [1.5, 2.6]}]}\n");
  ExpectRefused("edit t.csv --edits move.json -o o.csv", 1,
                {"field 'delta_mm': [1e+300,0,0] is beyond +-1e+15 mm"});
  WriteBytes(dir_ / "reach.json",
             "{\"edits\": [{\"op\": \"reach\", \"time_s\": 2, \"target_mm\": [0, -1e20, 0], "
             "\"range_s\": [1.5, 2.6]}]}\n");
  ExpectRefused("edit t.csv --edits reach.json -o o.csv", 1, {"field 'target_mm'", "is beyond"});
  // An output rate so low nothing could read the take back.
  ExpectRefused("clean t.csv -o c.csv --rate 1e-300", 2, {"'1e-300' is not a frame rate"});
  ExpectRefused("resample t.csv -o c.csv --rate 1e-300", 2, {"'1e-300' is not a frame rate"});
  // A huge --max-gap-s is "fill every gap", not an overflow that fills none.
  ToolRun r = Run("clean t.csv -o all.csv --max-gap-s 1e17 --report all.json -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = Run("clean t.csv -o big.csv --max-gap-s 1000 --report big.json -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(ReadBytes(dir_ / "all.json"))["totals"],
            nlohmann::json::parse(ReadBytes(dir_ / "big.json"))["totals"]);
  EXPECT_GT(nlohmann::json::parse(ReadBytes(dir_ / "all.json"))["totals"]["frames_filled"], 0);
}

TEST_F(SafetyTest, ABvhNested20000JointsDeepIsAnError) {
  std::string bvh =
      "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation\n";
  const int depth = 20000;
  for (int i = 1; i < depth; ++i)
    bvh += "JOINT J" + std::to_string(i) +
           "\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
  bvh += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int i = 0; i < depth; ++i) bvh += "}\n";
  bvh += "MOTION\nFrames: 1\nFrame Time: 0.01\n";
  for (int i = 0; i < 6 + 3 * (depth - 1); ++i) bvh += "0 ";
  WriteBytes(dir_ / "deep.bvh", bvh + "\n");
  ExpectRefused("convert deep.bvh copy.bvh", 1,
                {"deep.bvh:4002: 'JOINT' opens level 1001 of the hierarchy"});
  ExpectRefused("clean deep.bvh -o copy.bvh", 1, {"at most 1000 nested levels"});
}

TEST_F(SafetyTest, AnEditRangeOutsideTheTakeSaysSo) {
  WriteBytes(
      dir_ / "far.json",
      "{\"edits\": [{\"op\": \"velocity\", \"markers\": [\"TOOL\"], \"range_s\": [100, 102], "
      "\"time_s\": 101, \"delta_mm_per_s\": 5}]}\n");
  ExpectRefused(
      "edit t.csv --edits far.json -o o.csv", 1,
      {"range_s [100, 102] s lies outside marker 'TOOL': its motion runs from 0 s to 9.99167 s"});
}

// --- Messages that help ------------------------------------------------------------------

TEST_F(SafetyTest, AFolderOrAFifoAsInputIsNamedForWhatItIs) {
  fs::create_directories(dir_ / "takes.csv");
  ExpectRefused("info takes.csv", 2, {"takes.csv is a folder, not a file"});
  ASSERT_EQ(::mkfifo((dir_ / "pipe.csv").c_str(), 0644), 0);
  const FolderTree before = FolderSnapshot(dir_);
  const ToolRun r = Shell("cd " + dir_.string() +
                          " && timeout 20 " MOCAP_BIN_DIR "/mocap clean pipe.csv -o c.csv 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;  // 124 would be a hang
  EXPECT_NE(r.output.find("pipe.csv is a FIFO (named pipe), not a file"), std::string::npos)
      << r.output;
  EXPECT_EQ(Differences(before, FolderSnapshot(dir_)), "");
}

TEST_F(SafetyTest, AFailedWriteToStandardOutputIsAFailure) {
  const ToolRun r =
      Shell("cd " + dir_.string() + " && " MOCAP_BIN_DIR "/mocap info t.csv > /dev/full 2>" +
            (dir_ / "err.txt").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(ReadBytes(dir_ / "err.txt").find("cannot write to standard output"), std::string::npos);
  const ToolRun json =
      Shell("cd " + dir_.string() +
            " && " MOCAP_BIN_DIR "/mocap info --json t.csv > /dev/full 2>/dev/null");
  EXPECT_EQ(json.exit_code, 1);
}

}  // namespace
}  // namespace mocap
