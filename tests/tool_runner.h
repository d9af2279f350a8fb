// Running build/bin/mocap as a user does, for the tests of the program (tool_test,
// safety_test): a shell command's output (stdout and stderr together) and exit code.
#pragma once

#include <sys/wait.h>

#include <cstdio>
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

// `mocap ARGS`, with stderr folded into the output.
inline ToolRun Mocap(const std::string& args) {
  return Shell(std::string(MOCAP_BIN_DIR "/mocap ") + args + " 2>&1");
}

}  // namespace mocap::testing
