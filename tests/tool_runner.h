// Running build/bin/mocap as a user does, for the tests of the program (tool_test,
// safety_test): a shell command's output (stdout and stderr together) and exit code.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace mocap::testing {

struct ToolRun {
  int exit_code;
  std::string output;  // stdout and stderr together
};

// A shell command's standard output and exit code (-1 when it did not exit normally).
inline ToolRun Shell(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string out;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) out.append(buffer, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// Whether this build has AddressSanitizer (GCC says so with __SANITIZE_ADDRESS__, clang with
// __has_feature(address_sanitizer)): its runtime reserves terabytes of address space up
// front and catches a crash itself (a report and exit 1, not death by the signal).
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kUnderAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kUnderAddressSanitizer = true;
#else
inline constexpr bool kUnderAddressSanitizer = false;
#endif
#else
inline constexpr bool kUnderAddressSanitizer = false;
#endif

// "ulimit -v KB && ", a cap on the address space of what a shell command runs, to show that
// no allocation runs away; empty under AddressSanitizer.
inline std::string AddressSpaceCap(long kilobytes) {
  return kUnderAddressSanitizer ? std::string() : "ulimit -v " + std::to_string(kilobytes) + " && ";
}

// `mocap ARGS`, with stderr folded into the output.
inline ToolRun Mocap(const std::string& args) {
  return Shell(std::string(MOCAP_BIN_DIR "/mocap ") + args + " 2>&1");
}

// A test with a fresh folder of its own (under gtest's TempDir, named after the suite, the
// test and the process, emptied first), and small files written into it.
class ScratchDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = ::testing::TempDir() + "/" + info->test_suite_name() + "_" + std::to_string(::getpid()) +
           "_" + info->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  // `text` written to `name` in the folder; its path.
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }
  std::string dir_;
};

}  // namespace mocap::testing
