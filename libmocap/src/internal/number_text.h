// Number <-> text for the text formats (not installed). Shortest round-trip output, strict
// input with every spelling of NaN accepted as a gap.
#pragma once

#include <charconv>
#include <optional>
#include <string>
#include <string_view>

namespace mocap::internal {

// Appends the shortest decimal text that reads back to exactly `value` ("nan" never: the
// caller decides how a gap is spelled).
inline void AppendShortest(std::string* out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

// A number for a message: at most six significant digits ("1e+308", "0.25", "1.5e+07"),
// never the 309 digits std::to_string gives DBL_MAX.
inline std::string NumberText(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, 6);
  return std::string(buffer, result.ptr);
}

inline std::string_view TrimSpaces(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// True for nan, NaN, NAN, -nan, ... (a gap).
inline bool IsNanText(std::string_view s) {
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) s.remove_prefix(1);
  return s.size() == 3 && (s[0] == 'n' || s[0] == 'N') && (s[1] == 'a' || s[1] == 'A') &&
         (s[2] == 'n' || s[2] == 'N');
}

// The whole field as a finite double, or nothing (the caller reports it).
inline std::optional<double> ParseFiniteDouble(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double value = 0.0;
  const auto result = std::from_chars(s.data(), s.data() + s.size(), value);
  if (result.ec != std::errc() || result.ptr != s.data() + s.size() || s.empty()) return std::nullopt;
  if (!(value - value == 0.0)) return std::nullopt;  // inf
  return value;
}

}  // namespace mocap::internal
