// Where the real capture files are (../shared/data/capture beside the project, or
// $MOCAP_CAPTURE_DIR), and the rule for tests that need them: on a user's clone without the
// folder they skip with a message; under CI (MOCAP_REQUIRE_CAPTURE_DATA=1) they fail.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace mocap::testing {

inline std::string CaptureDir() {
  const char* env = std::getenv("MOCAP_CAPTURE_DIR");
  return env != nullptr ? env : MOCAP_SOURCE_DIR "/../shared/data/capture";
}
inline std::string CapturePath(const std::string& file) { return CaptureDir() + "/" + file; }
inline bool CaptureDataRequired() { return std::getenv("MOCAP_REQUIRE_CAPTURE_DATA") != nullptr; }

}  // namespace mocap::testing

#define MOCAP_NEED_CAPTURE_DATA()                                                           \
  do {                                                                                      \
    if (!std::filesystem::is_directory(::mocap::testing::CaptureDir())) {                   \
      if (::mocap::testing::CaptureDataRequired()) {                                        \
        FAIL() << "the real capture files are missing: " << ::mocap::testing::CaptureDir(); \
      }                                                                                     \
      GTEST_SKIP() << "no real capture files at " << ::mocap::testing::CaptureDir()         \
                   << " (they live in ../shared/data/capture beside the project)";          \
    }                                                                                       \
  } while (false)
