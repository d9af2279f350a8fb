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

// The power of ten of the last significant printed digit of a number that parsed:
// "12.345" -> -3, "120" -> 0, "1.55e-3" -> -5, "2E+2" -> 2. Zeros that end the decimals are
// padding, not digits ("596.881230" -> -5: a writer that prints six decimals of data rounded
// to five), so the step in which the value was rounded is 10^that. Only looks at the
// characters, so it costs less than the parse itself.
inline int LastDigitExponent(std::string_view s) {
  int exponent = 0;
  size_t end = s.size();
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == 'e' || s[i] == 'E') {
      std::string_view e = s.substr(i + 1);
      if (!e.empty() && e.front() == '+') e.remove_prefix(1);
      int value = 0;
      const auto r = std::from_chars(e.data(), e.data() + e.size(), value);
      if (r.ec == std::errc()) exponent = value;
      end = i;
      break;
    }
  }
  const size_t point = s.substr(0, end).find('.');
  if (point != std::string_view::npos) {
    size_t last = end;  // one past the last decimal that is not a padding zero
    while (last > point + 1 && s[last - 1] == '0') --last;
    exponent -= static_cast<int>(last - point - 1);
  }
  return exponent;
}

// 10^exponent of a unit worth `unit_mm`, in mm: the step of text printed to that digit.
// The exponent is held to [-300, 300] so that the result stays finite and non-zero; up to
// 22 in magnitude the power is exact, so the step is correctly rounded (0.001 m is 1 mm).
inline double DigitStepMm(int exponent, double unit_mm) {
  const int k = exponent < -300 ? 300 : exponent > 300 ? 300 : (exponent < 0 ? -exponent : exponent);
  double p = 1.0;
  for (int i = 0; i < k; ++i) p *= 10.0;
  return exponent < 0 ? unit_mm / p : unit_mm * p;
}

// The smallest printed step seen among a track's numbers, as a power of ten.
struct DigitStep {
  static constexpr int kNone = 1 << 30;
  int exponent = kNone;
  void See(std::string_view number) {
    const int e = LastDigitExponent(number);
    if (e < exponent) exponent = e;
  }
  // In mm, for numbers in units of `unit_mm`; 0 when no number was seen.
  double Mm(double unit_mm) const { return exponent == kNone ? 0.0 : DigitStepMm(exponent, unit_mm); }
};

}  // namespace mocap::internal
