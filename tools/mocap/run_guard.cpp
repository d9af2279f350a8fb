#include "run_guard.h"

#include <fmt/core.h>

#include <cstdio>
#include <exception>
#include <new>

namespace mocap::tool {

int RunGuarded(const std::string& command, const std::string& file,
               const std::function<int()>& run) {
  int code = 1;
  const std::string where = file.empty() ? command : command + ": " + file;
  try {
    code = run();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: out of memory (the take needs more memory than this machine has)\n",
                 where.c_str());
    code = 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: failed: %s\n", where.c_str(), e.what());
    code = 1;
  } catch (...) {
    std::fprintf(stderr, "%s: failed for an unknown reason\n", where.c_str());
    code = 1;
  }
  // Output that could not be written is a failure, whatever the command thought.
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "%s: cannot write to standard output\n", command.c_str());
    code = code == 0 ? 1 : code;
  }
  if (std::fflush(stderr) != 0 || std::ferror(stderr)) code = code == 0 ? 1 : code;
  return code;
}

}  // namespace mocap::tool
