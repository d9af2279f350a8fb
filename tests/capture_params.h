// The real capture files as the parameters of a value-parameterised test, one test per file,
// so that CTest (which runs each test of gtest_discover_tests on its own) spreads the
// real-data work over its jobs instead of running one long loop:
//
//   class FooRealFile : public ::testing::TestWithParam<std::string> {};
//   TEST_P(FooRealFile, ...) { MOCAP_NEED_CAPTURE_FILE(GetParam()); ... CapturePath(GetParam()) }
//   INSTANTIATE_TEST_SUITE_P(Capture, FooRealFile,
//                            ::testing::ValuesIn(CaptureFiles({".c3d", ".trc"})),
//                            CaptureFileTestName);
//
// The list is read when the test program starts: register such a program with
// gtest_discover_tests(... DISCOVERY_MODE PRE_TEST) (tests/CMakeLists.txt,
// mocap_capture_file_tests), so that CTest lists its tests from the folder as it is then. Without
// the folder the list holds one placeholder, kNoCaptureFolder, whose test skips, or fails under
// MOCAP_REQUIRE_CAPTURE_DATA=1, as MOCAP_NEED_CAPTURE_DATA does.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include "capture_data.h"

namespace mocap::testing {

inline constexpr const char* kNoCaptureFolder = "no_capture_folder";

// The file names (not paths) in CaptureDir() whose extension, in lower case, is one of
// `extensions` (e.g. ".c3d"), sorted; every regular file when `extensions` is empty except
// the folder's notes (.md). Never empty (kNoCaptureFolder without the folder).
inline std::vector<std::string> CaptureFiles(std::initializer_list<const char*> extensions) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(CaptureDir(), ec)) {
    if (!e.is_regular_file(ec)) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const bool wanted = extensions.size() == 0 ? ext != ".md"
                                               : std::find(extensions.begin(), extensions.end(),
                                                           ext) != extensions.end();
    if (wanted) files.push_back(e.path().filename().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) files.push_back(kNoCaptureFolder);
  return files;
}

// A test name for a file: its letters and digits, every other byte an underscore.
inline std::string CaptureFileTestName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

}  // namespace mocap::testing

// The start of a test of one capture file: skips (or fails under CI) when there is no folder.
#define MOCAP_NEED_CAPTURE_FILE(file)                                                        \
  do {                                                                                       \
    MOCAP_NEED_CAPTURE_DATA();                                                               \
    ASSERT_NE(std::string(file), ::mocap::testing::kNoCaptureFolder)                         \
        << "the tests were listed when " << ::mocap::testing::CaptureDir()                   \
        << " held none of their files; list them again (run ctest, or build) with it there"; \
  } while (false)
