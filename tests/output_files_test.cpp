// A run's outputs, on a real folder: an output that is an input (by path, through a
// symbolic link or a hard link) is refused before any work; nothing appears until Commit,
// and then every staged file at once; a set destroyed without a Commit leaves nothing, not
// even its temporaries; an output that is a folder is refused.
#include "mocap/io/output_files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace mocap {
namespace {

namespace fs = std::filesystem;

class OutputFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::path(::testing::TempDir()) / ("output_files_test_" + std::to_string(::getpid())))
               .string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    input_ = dir_ + "/take.csv";
    std::ofstream(input_) << "raw bytes\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::string Read(const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  size_t FileCount() const {
    size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir_)) n += e.is_regular_file() ? 1 : 0;
    return n;
  }
  std::string dir_, input_;
};

TEST_F(OutputFilesTest, AnOutputThatIsAnInputIsRefused) {
  fs::create_symlink(input_, dir_ + "/link.csv");
  fs::create_hard_link(input_, dir_ + "/hard.csv");
  for (const std::string out : {input_, dir_ + "/link.csv", dir_ + "/hard.csv",
                                dir_ + "/../" + fs::path(dir_).filename().string() + "/take.csv"}) {
    OutputFiles files;
    ASSERT_TRUE(files.AddInput(input_, "the input take").ok());
    const Status s = files.AddOutput(out, "-o");
    EXPECT_FALSE(s.ok()) << out;
    EXPECT_NE(s.message().find("the input take"), std::string::npos) << s.message();
  }
  EXPECT_EQ(Read(input_), "raw bytes\n");
}

TEST_F(OutputFilesTest, NothingAppearsBeforeCommitAndEverythingAfter) {
  {
    OutputFiles files;
    ASSERT_TRUE(files.AddInput(input_, "the input take").ok());
    ASSERT_TRUE(files.AddOutput(dir_ + "/a.csv", "-o").ok());
    ASSERT_TRUE(files.AddOutput(dir_ + "/a.json", "--report").ok());
    ASSERT_TRUE(files.Stage(dir_ + "/a.csv", "cleaned\n").ok());
    ASSERT_TRUE(files.Stage(dir_ + "/a.json", "{}\n").ok());
    EXPECT_FALSE(fs::exists(dir_ + "/a.csv"));
    EXPECT_FALSE(fs::exists(dir_ + "/a.json"));
    ASSERT_TRUE(files.Commit().ok());
  }
  EXPECT_EQ(Read(dir_ + "/a.csv"), "cleaned\n");
  EXPECT_EQ(Read(dir_ + "/a.json"), "{}\n");
  EXPECT_EQ(FileCount(), 3u);  // the input and the two outputs: no temporaries left
}

TEST_F(OutputFilesTest, WithoutCommitNothingIsLeft) {
  {
    OutputFiles files;
    ASSERT_TRUE(files.AddOutput(dir_ + "/b.csv", "-o").ok());
    ASSERT_TRUE(files.Stage(dir_ + "/b.csv", "half a run\n").ok());
  }
  EXPECT_FALSE(fs::exists(dir_ + "/b.csv"));
  EXPECT_EQ(FileCount(), 1u);  // only the input
}

TEST_F(OutputFilesTest, AFolderIsNoOutputAndTwoOutputsNeedTwoPaths) {
  fs::create_directories(dir_ + "/sub");
  OutputFiles files;
  EXPECT_FALSE(files.AddOutput(dir_ + "/sub", "-o").ok());
  ASSERT_TRUE(files.AddOutput(dir_ + "/c.csv", "-o").ok());
  EXPECT_FALSE(files.AddOutput(dir_ + "/c.csv", "--report").ok());
}

}  // namespace
}  // namespace mocap
