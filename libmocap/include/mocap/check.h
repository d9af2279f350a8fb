// MOCAP_CHECK: stops the program with file:line and the failed condition when a programmer
// error (a broken precondition of the API) is detected. Not for bad input: use Status.
#pragma once

namespace mocap::internal {
[[noreturn]] void CheckFailed(const char* file, int line, const char* condition, const char* what);
}  // namespace mocap::internal

#define MOCAP_CHECK(condition, what)                                                        \
  do {                                                                                      \
    if (!(condition)) ::mocap::internal::CheckFailed(__FILE__, __LINE__, #condition, what); \
  } while (false)
