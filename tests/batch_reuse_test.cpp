// `mocap batch` over outputs already there (docs/commands.md, "batch"): an output is reused
// only when its report records the very take, by path and bytes; another shoot's outputs of
// the same names are never replaced without --force; batches racing into one folder end
// with whole outputs. Each case asserts the exit code, the message and, byte for byte, which
// outputs changed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "capture_data.h"
#include "file_util.h"
#include "mocap/io/take_file.h"
#include "tool_runner.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;
using testing::Mocap;
using testing::Shell;
using testing::ToolRun;

using testing::ReadBytes;
using testing::WriteBytes;

// FNV-1a 64, written again here from its definition (checked on the published vectors
// below), to check the reports' record independently of the program's code.
uint64_t Fnv(const std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

int64_t MtimeNs(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return static_cast<int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
}

void SetMtimeNs(const fs::path& p, int64_t ns) {
  const timespec t = {static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
  const timespec times[2] = {t, t};
  ASSERT_EQ(::utimensat(AT_FDCWD, p.c_str(), times, 0), 0) << p;
}

// The cleaned takes and reports of a batch's folder (not its summaries), by name, with the
// bytes of the takes and the reports' "input_file" (a report's timing differs run to run).
std::map<std::string, std::string> Outputs(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(e.path(), dir).string();
    if (!e.is_regular_file() || name.rfind("batch_summary", 0) == 0) continue;
    if (name.size() > 12 && name.substr(name.size() - 12) == ".report.json") {
      files[name] = nlohmann::json::parse(ReadBytes(e.path()))["input_file"].dump();
    } else {
      files[name] = ReadBytes(e.path());
    }
  }
  return files;
}

nlohmann::json Summary(const fs::path& out) {
  return nlohmann::json::parse(ReadBytes(out / "batch_summary.json"));
}

class BatchReuseTest : public testing::ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    root_ = fs::canonical(dir_);  // as the reports record paths
  }
  // A shoot of three takes with fixed names: the bundled take and two real captures.
  void Shoot(const fs::path& day, const std::string& csv, const std::string& trc,
             const std::string& c3d) {
    WriteBytes(day / "sample_take.csv", ReadBytes(csv));
    WriteBytes(day / "walk.trc", ReadBytes(trc));
    WriteBytes(day / "sub/jump.c3d", ReadBytes(c3d));
  }
  ToolRun Batch(const std::string& args) { return Mocap("batch " + args + " -j 2"); }
  fs::path root_;
};

TEST(Fnv1a64, PublishedVectors) {
  EXPECT_EQ(Fnv(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Fnv("foobar"), 0x85944171f73967e8ULL);
}

TEST_F(BatchReuseTest, AnotherShootsTakesOfTheSameNamesFailAndItsOutputsStay) {
  MOCAP_NEED_CAPTURE_DATA();
  Shoot(root_ / "dayA", MOCAP_SOURCE_DIR "/data/sample_take.csv",
        testing::CapturePath("btk_MOTEK_ballet_reduced.trc"),
        testing::CapturePath("c3dorg_s16_basketball.c3d"));
  Shoot(root_ / "dayB", MOCAP_SOURCE_DIR "/data/sample_take_truth.csv",
        testing::CapturePath("opensim_dataWithBlanksForMissingMarkers.trc"),
        testing::CapturePath("ezc3d_Optotrak.c3d"));
  WriteBytes(root_ / "dayB/extra.csv", ReadBytes(MOCAP_SOURCE_DIR "/data/sample_take.csv"));
  const fs::path out = root_ / "cleaned", ref = root_ / "refB";
  ToolRun r = Batch((root_ / "dayA").string() + " -o " + out.string() + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto day_a = Outputs(out);
  ASSERT_EQ(day_a.size(), 6u);  // three takes and their reports
  // dayB's own cleanup, into a folder of its own, to compare with below.
  r = Batch((root_ / "dayB").string() + " -o " + ref.string() + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;

  // dayB into dayA's folder: its three takes of dayA's names fail, naming the output and
  // both takes; its new take is cleaned; dayA's outputs are untouched.
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) SetMtimeNs(root_ / "dayB/walk.trc", MtimeNs(out / "walk.trc") + 5000000000);
    r = Batch((root_ / "dayB").string() + " -o " + out.string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    for (const std::string take : {"sample_take.csv", "walk.trc", "sub/jump.c3d"}) {
      const std::string message =
          (out / take).string() + " was cleaned from " + (root_ / "dayA" / take).string() +
          " (its report " + (out / take).string() + ".report.json says so), not from " +
          (root_ / "dayB" / take).string() + ": mocap batch never replaces another take's output";
      EXPECT_NE(r.output.find(message), std::string::npos) << message << "\n" << r.output;
    }
    const std::string counts =
        pass == 0 ? "1 cleaned, 0 skipped, 3 failed" : "0 cleaned, 1 skipped, 3 failed";
    EXPECT_NE(r.output.find(counts), std::string::npos) << r.output;
    auto now = Outputs(out);
    EXPECT_EQ(now.at("extra.csv"), ReadBytes(ref / "extra.csv"));
    now.erase("extra.csv");
    now.erase("extra.csv.report.json");
    EXPECT_EQ(now, day_a) << "pass " << pass;
  }
  // --force replaces them: dayB's outputs, as dayB's own batch made them.
  r = Batch((root_ / "dayB").string() + " -o " + out.string() + " -q --force");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const std::string take : {"sample_take.csv", "walk.trc", "sub/jump.c3d", "extra.csv"})
    EXPECT_EQ(ReadBytes(out / take), ReadBytes(ref / take)) << take;
  EXPECT_EQ(Summary(out)["cleaned"], 4);
}

TEST_F(BatchReuseTest, TheBytesDecideWhetherATakeIsUpToDate) {
  MOCAP_NEED_CAPTURE_DATA();
  Shoot(root_ / "in", MOCAP_SOURCE_DIR "/data/sample_take.csv",
        testing::CapturePath("btk_MOTEK_ballet_reduced.trc"),
        testing::CapturePath("c3dorg_s16_basketball.c3d"));
  const fs::path in = root_ / "in", out = root_ / "out";
  ToolRun r = Batch(in.string() + " -o " + out.string() + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The report records the take by content.
  const nlohmann::json record =
      nlohmann::json::parse(ReadBytes(out / "sample_take.csv.report.json"))["input_file"];
  const std::string bytes = ReadBytes(in / "sample_take.csv");
  EXPECT_EQ(record["path"], (in / "sample_take.csv").string());
  EXPECT_EQ(record["size_bytes"], bytes.size());
  EXPECT_EQ(record["mtime_ns"], MtimeNs(in / "sample_take.csv"));
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(Fnv(bytes)));
  EXPECT_EQ(record["fnv1a64"], hex);
  EXPECT_EQ(record["read_options"], nlohmann::json({{"units", nullptr}, {"bvh_unit_mm", nullptr}}));

  // Unchanged: skipped, nothing rewritten.
  const auto first = Outputs(out);
  const int64_t written = MtimeNs(out / "walk.trc");
  r = Batch(in.string() + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("0 cleaned, 3 skipped, 0 failed"), std::string::npos) << r.output;
  EXPECT_EQ(MtimeNs(out / "walk.trc"), written);
  // Touched, the same bytes: the hash says it is the take cleaned, so it is skipped.
  SetMtimeNs(in / "walk.trc", written + 60000000000);
  r = Batch(in.string() + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("walk.trc skipped (outputs up to date)"), std::string::npos) << r.output;
  EXPECT_EQ(Outputs(out), first);
  // Edited in place to other bytes of the same size, its time put back: cleaned again.
  std::string edited = bytes;
  const size_t digit = edited.find_last_of("0123456789");  // of the last coordinate
  edited[digit] = edited[digit] == '9' ? '8' : static_cast<char>(edited[digit] + 1);
  const int64_t taken = MtimeNs(in / "sample_take.csv");
  WriteBytes(in / "sample_take.csv", edited);
  SetMtimeNs(in / "sample_take.csv", taken);
  r = Batch(in.string() + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 cleaned, 2 skipped, 0 failed"), std::string::npos) << r.output;
  EXPECT_NE(ReadBytes(out / "sample_take.csv"), first.at("sample_take.csv"));
  EXPECT_EQ(ReadBytes(out / "walk.trc"), first.at("walk.trc"));
  EXPECT_EQ(
      nlohmann::json::parse(ReadBytes(out / "sample_take.csv.report.json"))["input_file"]["fnv1a64"]
          .get<std::string>()
          .size(),
      16u);
  // Read another way (--units): cleaned again, every CSV; the others ignore the flag.
  r = Batch(in.string() + " -o " + out.string() + " --units cm");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("sample_take.csv cleaned"), std::string::npos) << r.output;
}

// A report of an older mocap has no input_file: its take's bytes are unknown, so it is
// cleaned again when the report names a take of the same file name, and another take's
// output (it fails) when not.
TEST_F(BatchReuseTest, AReportWithoutTheRecordIsNeverTrusted) {
  const fs::path in = root_ / "in", out = root_ / "out";
  WriteBytes(in / "a.csv", ReadBytes(MOCAP_SOURCE_DIR "/data/sample_take.csv"));
  WriteBytes(in / "b.csv", ReadBytes(MOCAP_SOURCE_DIR "/data/sample_take.csv"));
  ToolRun r = Batch(in.string() + " -o " + out.string() + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const std::string take : {"a.csv", "b.csv"}) {
    nlohmann::ordered_json report =
        nlohmann::ordered_json::parse(ReadBytes(out / (take + ".report.json")));
    report.erase("input_file");
    if (take == "b.csv") report["input"] = "elsewhere/c.csv";
    WriteBytes(out / (take + ".report.json"), report.dump(1));
  }
  const std::string b_before = ReadBytes(out / "b.csv.report.json");
  r = Batch(in.string() + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("a.csv cleaned"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find((out / "b.csv").string() + " was cleaned from elsewhere/c.csv"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(nlohmann::json::parse(ReadBytes(out / "a.csv.report.json"))["input_file"].is_null());
  EXPECT_EQ(ReadBytes(out / "b.csv.report.json"), b_before);
}

// Two batches of one shoot into one folder at once, again and again: both finish (exit 0,
// no error), and every output is whole and the one a single batch writes.
TEST_F(BatchReuseTest, TwoBatchesIntoOneFolderAtOnceEndWithWholeOutputs) {
  // 24 takes of a second each (the bundled take's first 120 frames), each in a folder of
  // its own below a folder of its own: the two batches make the same folders at once.
  const fs::path in = root_ / "in", ref = root_ / "ref";
  std::string take = ReadBytes(MOCAP_SOURCE_DIR "/data/sample_take.csv");
  size_t end = 0;
  for (int line = 0; line < 124; ++line) end = take.find('\n', end) + 1;
  take.resize(end);
  for (int i = 0; i < 24; ++i) WriteBytes(in / ("f" + std::to_string(i)) / "g/take.csv", take);
  ToolRun r = Mocap("batch " + in.string() + " -o " + ref.string() + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto expected = Outputs(ref);
  const std::string batch = std::string(MOCAP_BIN_DIR "/mocap batch ") + in.string() + " -j 2 -q";
  for (int round = 0; round < 4; ++round) {
    const fs::path out = root_ / ("out" + std::to_string(round));
    const std::string one = batch + " -o " + out.string();
    r = Shell("(" + one + " > " + dir_ + "/a.txt 2>&1; echo \"a $?\") & (" + one + " > " + dir_ +
              "/b.txt 2>&1; echo \"b $?\") & wait; cat " + dir_ + "/a.txt " + dir_ + "/b.txt");
    EXPECT_NE(r.output.find("a 0"), std::string::npos) << "round " << round << ":\n" << r.output;
    EXPECT_NE(r.output.find("b 0"), std::string::npos) << "round " << round << ":\n" << r.output;
    EXPECT_EQ(r.output.find("cannot"), std::string::npos) << r.output;
    EXPECT_EQ(Outputs(out), expected) << "round " << round;
    for (const auto& e : fs::recursive_directory_iterator(out))
      EXPECT_NE(e.path().filename().string()[0], '.') << "a temporary was left: " << e.path();
    for (int i = 0; i < 24; ++i)
      EXPECT_TRUE(ReadTake((out / ("f" + std::to_string(i)) / "g/take.csv").string()).ok()) << i;
  }
}

}  // namespace
}  // namespace mocap
