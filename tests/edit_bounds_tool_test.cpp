// Issue 29's edit lists that crashed `mocap edit` (exit 139, 134) or did nothing silently,
// run as the user ran them: each is refused with exit code 1 (an edit list that cannot be
// applied, docs/commands.md "exit codes"), a message naming the edit (index and op), the
// field, the value and the bound, and the folder exactly as it was (no partial output).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "capture_data.h"
#include "file_util.h"
#include "tool_runner.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;
using testing::Shell;
using testing::ToolRun;

using testing::FolderSnapshot;
using testing::ReadBytes;

class EditBoundsTool : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("edit_bounds_tool_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy_file(MOCAP_SOURCE_DIR "/data/sample_take.csv", dir_ / "t.csv");
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  // `mocap edit TAKE --edits e.json -o o.csv` with `edit` as the list's one edit: exit 1, the
  // message's parts, and the folder unchanged.
  void ExpectRefused(const std::string& take, const std::string& edit,
                     const std::vector<std::string>& parts, const std::string& out = "o.csv") {
    std::ofstream(dir_ / "e.json") << "{\"edits\": [" << edit << "]}\n";
    const auto before = FolderSnapshot(dir_);
    const ToolRun r = Shell("cd " + dir_.string() + " && " MOCAP_BIN_DIR "/mocap edit " + take +
                            " --edits e.json -o " + out + " 2>&1");
    EXPECT_EQ(r.exit_code, 1) << edit << "\n" << r.output;
    for (const std::string& part : parts)
      EXPECT_NE(r.output.find(part), std::string::npos) << "no '" << part << "' in\n" << r.output;
    EXPECT_TRUE(FolderSnapshot(dir_) == before) << "the folder changed: " << edit;
  }
  // A copy of the CMU take in the folder, as `name`.
  std::string Cmu(const std::string& name = "cmu.bvh") {
    fs::copy_file(testing::CapturePath("cmu_131_01.bvh"), dir_ / name);
    return name;
  }
  fs::path dir_;
};

TEST_F(EditBoundsTool, TinyTimeScaleFactor) {
  ExpectRefused(
      "t.csv",
      R"({"op": "time_scale", "markers": ["RHAND"], "factor": 1e-12, "range_s": [1.5, 1.6]})",
      {"e.json: edit 0 (time_scale): field 'factor': 1e-12 would make range_s [1.5, 1.6] s last",
       "allowed: at least"});
}

TEST_F(EditBoundsTool, TinyDuration) {
  ExpectRefused(
      "t.csv",
      R"({"op": "time_scale", "markers": ["RHAND"], "duration_s": 1e-13, "range_s": [1.5, 1.6]})",
      {"edit 0 (time_scale): field 'duration_s': 1e-13", "allowed: at least"});
}

TEST_F(EditBoundsTool, ScalesOverANarrowRange) {
  for (const char* op : {"time_scale", "arc_length_scale", "time_arc_length_scale"}) {
    ExpectRefused("t.csv",
                  std::string(R"({"op": ")") + op +
                      R"(", "markers": ["RHAND"], "factor": 2, "range_s": [1.5, 1.500000000001]})",
                  {std::string("edit 0 (") + op +
                       "): field 'range_s': [1.5, 1.500000000001] s is 1.00009e-12",
                   "s wide, narrower than the edit engine resolves", "allowed: at least"});
  }
}

TEST_F(EditBoundsTool, TranslateAndVelocityOverAFemtosecond) {
  for (const char* op : {"temporal_translate", "velocity"}) {
    const std::string field = std::string(op) == "velocity" ? "delta_mm_per_s" : "delta_mm";
    ExpectRefused("t.csv",
                  std::string(R"({"op": ")") + op + R"(", "markers": ["RHAND"], ")" + field +
                      R"(": 5, "time_s": 1.5000000000000005, "range_s": [1.5, 1.500000000000001]})",
                  {std::string("edit 0 (") + op + "): field 'range_s'", "allowed: at least"});
  }
}

TEST_F(EditBoundsTool, IkMoveOverANarrowRange) {
  MOCAP_NEED_CAPTURE_DATA();
  ExpectRefused(Cmu(),
                R"({"op": "spatial_translate", "markers": ["LeftKnee"], "delta_mm": [10, 0, 0],)"
                R"( "time_s": 1.5000000000005, "range_s": [1.5, 1.500000000001]})",
                {"edit 0 (spatial_translate): field 'range_s'", "allowed: at least"}, "o.bvh");
}

TEST_F(EditBoundsTool, RotateOutsideTheTake) {
  MOCAP_NEED_CAPTURE_DATA();
  ExpectRefused(Cmu(),
                R"({"op": "rotate", "markers": ["LeftKnee"], "axis": [1, 0, 0], "angle_deg": 10,)"
                R"( "time_s": 100.5, "range_s": [100, 101]})",
                {"edit 0 (rotate): range_s [100, 101] s holds no frame of the take, which runs "
                 "from 0 s to 8.27"},
                "o.bvh");
}

// A frame every 1e15 s: the time scale segfaulted. Either it applies or it is refused, never
// a crash; a range a few ulps wide there is refused.
TEST_F(EditBoundsTool, TimeScaleFarFromZero) {
  MOCAP_NEED_CAPTURE_DATA();
  std::ifstream in(testing::CapturePath("cmu_131_01.bvh"));
  std::ofstream out(dir_ / "far.bvh");
  std::string line;
  int rows = -1;
  while (std::getline(in, line) && rows < 30) {
    const bool frames = line.rfind("Frames:", 0) == 0, time = line.rfind("Frame Time:", 0) == 0;
    out << (frames ? "Frames: 30" : time ? "Frame Time: 1e15" : line) << "\n";
    if (rows >= 0) ++rows;
    if (time) rows = 0;
  }
  out.close();
  std::ofstream(dir_ / "e.json")
      << R"({"edits": [{"op": "time_scale", "factor": 2, "range_s": [1e15, 3e15]}]})";
  const ToolRun r = Shell("cd " + dir_.string() +
                          " && " MOCAP_BIN_DIR "/mocap edit far.bvh --edits e.json -o o.bvh 2>&1");
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.exit_code << "\n" << r.output;
  if (r.exit_code == 0) {
    const ToolRun info = Shell("cd " + dir_.string() + " && " MOCAP_BIN_DIR "/mocap info o.bvh");
    EXPECT_EQ(info.exit_code, 0) << info.output;
  }
  ExpectRefused(
      "far.bvh",
      R"({"op": "time_scale", "factor": 2, "range_s": [1000000000000000, 1000000000000001]})",
      {"edit 0 (time_scale): field 'range_s'", "allowed: at least"}, "o2.bvh");
}

// Ceres' own log lines never reach the user: an IK move of LHipJoint (which sits on its
// chain's root) prints only mocap's lines.
TEST_F(EditBoundsTool, IkPrintsOnlyOurMessages) {
  MOCAP_NEED_CAPTURE_DATA();
  std::ofstream(dir_ / "e.json")
      << R"({"edits": [{"op": "spatial_translate", "markers": ["LHipJoint"], "delta_mm": [10, 0, 0],)"
      << R"( "time_s": 2, "range_s": [1.5, 2.5]}]})";
  const ToolRun r = Shell("cd " + dir_.string() + " && " MOCAP_BIN_DIR "/mocap edit " + Cmu() +
                          " --edits e.json -o o.bvh 2>&1 >/dev/null");
  std::istringstream lines(r.output);
  std::string l;
  while (std::getline(lines, l))
    EXPECT_EQ(l.rfind("mocap edit: ", 0), 0u) << "not one of our messages: " << l;
}

}  // namespace
}  // namespace mocap
