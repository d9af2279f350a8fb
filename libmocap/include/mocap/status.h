// Errors for bad files and bad user input: a code plus a message that names the file, the
// place (line, column, byte offset) and what was expected. Algorithms report outcomes in
// their result structs instead; programmer errors are MOCAP_CHECK failures (check.h).
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace mocap {

enum class ErrorCode {
  kOk = 0,
  kIoError,          // the file could not be opened, read, written or renamed
  kParseError,       // the text or bytes do not follow the format
  kInvalidArgument,  // a value given by the caller is out of its allowed range
  kInconsistent,     // the parts of the input contradict each other
};

// Name of an error code, for messages ("parse error").
const char* ErrorCodeName(ErrorCode code);

class Status {
 public:
  Status() = default;  // OK
  Status(ErrorCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status Ok() { return {}; }

  bool ok() const { return code_ == ErrorCode::kOk; }
  ErrorCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "parse error: data/take.csv:12:4: expected a number, found 'x'"
  std::string ToString() const;

 private:
  ErrorCode code_ = ErrorCode::kOk;
  std::string message_;
};

// A value or the Status that explains why there is none.
template <typename T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}         // NOLINT: implicit by design
  Result(Status status) : v_(std::move(status)) {}  // NOLINT: must not be OK

  bool ok() const { return std::holds_alternative<T>(v_); }
  const Status& status() const {
    static const Status kOkStatus;
    return ok() ? kOkStatus : std::get<Status>(v_);
  }
  T& value() & { return std::get<T>(v_); }
  const T& value() const& { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, Status> v_;
};

}  // namespace mocap
