// Number <-> text for the text formats (not installed). Shortest round-trip output, strict
// input with every spelling of NaN accepted as a gap.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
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
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, 6);
  return std::string(buffer, result.ptr);
}

inline std::string_view TrimSpaces(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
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
  if (result.ec != std::errc() || result.ptr != s.data() + s.size() || s.empty())
    return std::nullopt;
  if (!(value - value == 0.0)) return std::nullopt;  // inf
  return value;
}

// The power of ten of the last significant printed digit of a number that parsed:
// "12.345" -> -3, "120" -> 0, "1.55e-3" -> -5, "2E+2" -> 2. Zeros that end the decimals are
// padding, not digits ("596.881230" -> -5: a writer that prints six decimals of data rounded
// to five), so the step in which the value was rounded is 10^that.
//
// The readers call this for every number, so the usual case (a point among the last eight
// characters, no exponent) reads the eight bytes that end the number in one load and finds
// the point and the padding zeros with bit operations. Those bytes may begin before the
// number: `text` is where the text holding it starts, so that they are never read from
// outside it. Anything else goes through LastDigitExponentSlow.
inline int LastDigitExponentSlow(std::string_view s);

inline int LastDigitExponent(std::string_view s, const char* text) {
  constexpr uint64_t kOnes = 0x0101010101010101ull, kHigh = 0x8080808080808080ull,
                     kLow = 0x7F7F7F7F7F7F7F7Full;
  const char* const end = s.data() + s.size();
  if (end - text < 8) return LastDigitExponentSlow(s);
  uint64_t w;
  std::memcpy(&w, end - 8, 8);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  w = __builtin_bswap64(w);
#endif
  // Little-endian order: the number's last character is the highest byte.
  const uint64_t x = w ^ (kOnes * '0');  // digits become 0..9
  const uint64_t not_digit = (((x & kLow) + kOnes * (0x80 - 10)) | x) & kHigh;
  if (not_digit == 0) return LastDigitExponentSlow(s);  // eight digits
  const int last = 7 - __builtin_clzll(not_digit) / 8;  // the last byte that is not a digit
  const char* point = end - 8 + last;
  if (*point != '.' || point < s.data()) return LastDigitExponentSlow(s);  // exponent, integer
  const uint64_t not_zero = (((x & kLow) + kLow) | x) & kHigh;  // the point's byte is set
  const int padding = __builtin_clzll(not_zero) / 8;            // '0's at the end
  return -(7 - last - padding);
}

// The same for a number on its own.
inline int LastDigitExponent(std::string_view s) { return LastDigitExponent(s, s.data()); }

inline int LastDigitExponentSlow(std::string_view s) {
  const char* const first = s.data();
  auto digits_before = [first](const char* p) {
    while (p != first && static_cast<unsigned>(p[-1] - '0') < 10u) --p;
    return p;
  };
  const char* end = first + s.size();
  const char* p = digits_before(end);
  if (p == first) return 0;  // an integer
  int exponent = 0;
  if (p[-1] != '.' && p != end) {  // an exponent: "e5", "E-3", "e+07"
    const char* mark = p - 1;
    const bool sign = (*mark == '-' || *mark == '+') && mark != first && (mark[-1] | 0x20) == 'e';
    if (!sign && (*mark | 0x20) != 'e') return 0;
    std::from_chars(p, end, exponent);
    if (sign && *mark == '-') exponent = -exponent;
    end = sign ? mark - 1 : mark;
    p = digits_before(end);
    if (p == first) return exponent;
  }
  if (p[-1] == '.') {
    while (end != p && end[-1] == '0') --end;  // padding zeros are not digits
    exponent -= static_cast<int>(end - p);
  }
  return exponent;
}

// 10^exponent of a unit worth `unit_mm`, in mm: the step of text printed to that digit.
// The exponent is held to [-300, 300] so that the result stays finite and non-zero; up to
// 22 in magnitude the power is exact, so the step is correctly rounded (0.001 m is 1 mm).
inline double DigitStepMm(int exponent, double unit_mm) {
  const int k = exponent < -300  ? 300
                : exponent > 300 ? 300
                                 : (exponent < 0 ? -exponent : exponent);
  double p = 1.0;
  for (int i = 0; i < k; ++i) p *= 10.0;
  return exponent < 0 ? unit_mm / p : unit_mm * p;
}

// The smallest printed step seen among a track's numbers, as a power of ten.
struct DigitStep {
  static constexpr int kNone = 1 << 30;
  int exponent = kNone;
  // `text`: where the text holding the number starts (see LastDigitExponent).
  void See(std::string_view number, const char* text) {
    const int e = LastDigitExponent(number, text);
    if (e < exponent) exponent = e;
  }
  // In mm, for numbers in units of `unit_mm`; 0 when no number was seen.
  double Mm(double unit_mm) const {
    return exponent == kNone ? 0.0 : DigitStepMm(exponent, unit_mm);
  }
};

}  // namespace mocap::internal
