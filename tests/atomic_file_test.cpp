#include "mocap/io/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>

namespace mocap {
namespace {

TEST(WriteFileAtomically, WritesReplacesAndLeavesNoTemporary) {
  const std::string dir = ::testing::TempDir() + "/atomic_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/out.bin";
  const std::string first("binary\0with a NUL\n", 18), second = "shorter";
  ASSERT_TRUE(WriteFileAtomically(path, first).ok());
  EXPECT_EQ(ReadFileToString(path).value(), first);
  ASSERT_TRUE(WriteFileAtomically(path, second).ok());
  EXPECT_EQ(ReadFileToString(path).value(), second);
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  // An ordinary file's permissions (not mkstemp's 0600).
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask);
}

TEST(WriteFileAtomically, FailureLeavesTheOldFileAndNamesThePath) {
  const std::string dir = ::testing::TempDir() + "/atomic_test_fail";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/target_is_a_folder");
  const Status s = WriteFileAtomically(dir + "/target_is_a_folder", "data");
  ASSERT_FALSE(s.ok());
  // Refused before any temporary is made: a folder is never replaced.
  EXPECT_EQ(s.code(), ErrorCode::kInvalidArgument);
  EXPECT_NE(s.message().find("target_is_a_folder is a folder"), std::string::npos) << s.message();
  EXPECT_TRUE(std::filesystem::is_directory(dir + "/target_is_a_folder"));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);  // the temporary is gone
}

}  // namespace
}  // namespace mocap
