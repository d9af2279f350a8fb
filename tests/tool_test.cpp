// The mocap program as a user runs it: exit codes, messages, and files written (or not).
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "mocap/io/csv.h"

namespace mocap {
namespace {

struct ToolRun {
  int exit_code;
  std::string output;  // stdout and stderr together
};

ToolRun Mocap(const std::string& args) {
  const std::string command = std::string(MOCAP_BIN_DIR "/mocap ") + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string out;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) out.append(buffer, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

class ToolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/tool_test_" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  std::string dir_;
  const std::string sample_ = MOCAP_SOURCE_DIR "/data/sample_take.csv";
};

TEST_F(ToolTest, ResampleUpsamplesTheSampleTake) {
  const ToolRun r = Mocap("resample " + sample_ + " -o " + dir_ + "/out.csv --rate 240");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1200 frames at 120 Hz -> 2399 frames at 240 Hz"), std::string::npos) << r.output;
  const Take in = ReadCsv(sample_).value().take;
  const Take out = ReadCsv(dir_ + "/out.csv").value().take;
  EXPECT_EQ(out.frame_rate_hz, 240.0);
  ASSERT_EQ(out.tracks.size(), in.tracks.size());
  for (size_t k = 0; k < in.tracks.size(); ++k) {
    for (int i = 0; i < in.FrameCount(); ++i) {
      // Every other output frame is an input frame: the same point, or a gap where it was one.
      ASSERT_EQ(out.tracks[k].IsValid(2 * i), in.tracks[k].IsValid(i)) << in.tracks[k].name << " " << i;
      if (in.tracks[k].IsValid(i)) {
        EXPECT_LT((out.tracks[k].positions_mm.row(2 * i) - in.tracks[k].positions_mm.row(i)).norm(), 1e-6);
      }
    }
  }
}

TEST_F(ToolTest, ResampleSelectsMarkers) {
  const ToolRun r = Mocap("resample " + sample_ + " -o " + dir_ + "/two.csv --marker TOOL --marker FLOOR");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Take out = ReadCsv(dir_ + "/two.csv").value().take;
  ASSERT_EQ(out.tracks.size(), 2u);
  EXPECT_EQ(out.tracks[0].name, "TOOL");
  const ToolRun bad = Mocap("resample " + sample_ + " -o " + dir_ + "/none.csv --marker NOPE");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("no marker named 'NOPE'"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/none.csv"));
}

TEST_F(ToolTest, BadInputFailsWithAMessageAndWritesNothing) {
  std::FILE* f = std::fopen((dir_ + "/broken.csv").c_str(), "w");
  std::fputs("frame,time_s,A_x,A_y,A_z\n0,0,1,2,3\n1,0.01,1,two,3\n", f);
  std::fclose(f);
  const ToolRun r = Mocap("resample " + dir_ + "/broken.csv -o " + dir_ + "/out.csv");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("broken.csv:3: field 4 ('A_y')"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/out.csv"));

  const ToolRun missing = Mocap("resample " + dir_ + "/absent.csv -o " + dir_ + "/out.csv");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("absent.csv: cannot open"), std::string::npos) << missing.output;

  const ToolRun format = Mocap("resample " + sample_ + " -o " + dir_ + "/out.xyz");
  EXPECT_EQ(format.exit_code, 1);
  EXPECT_NE(format.output.find("cannot tell the format from the extension '.xyz'"), std::string::npos) << format.output;
}

TEST_F(ToolTest, UsageErrorsExitTwo) {
  EXPECT_EQ(Mocap("").exit_code, 2);
  EXPECT_EQ(Mocap("resample").exit_code, 2);
  EXPECT_EQ(Mocap("resample a.csv -o b.csv --rate -5").exit_code, 2);
  EXPECT_EQ(Mocap("frobnicate").exit_code, 2);
  EXPECT_EQ(Mocap("--help").exit_code, 0);
}

}  // namespace
}  // namespace mocap
