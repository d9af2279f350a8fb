#include "mocap/status.h"

#include <cstdio>
#include <cstdlib>

#include "mocap/check.h"

namespace mocap {

const char* ErrorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::kOk:
      return "ok";
    case ErrorCode::kIoError:
      return "i/o error";
    case ErrorCode::kParseError:
      return "parse error";
    case ErrorCode::kInvalidArgument:
      return "invalid argument";
    case ErrorCode::kInconsistent:
      return "inconsistent input";
  }
  return "unknown error";
}

std::string Status::ToString() const {
  if (ok()) return "ok";
  return std::string(ErrorCodeName(code_)) + ": " + message_;
}

namespace internal {
void CheckFailed(const char* file, int line, const char* condition, const char* what) {
  std::fprintf(stderr, "%s:%d: check failed: %s (%s)\n", file, line, condition, what);
  std::abort();
}
}  // namespace internal

}  // namespace mocap
