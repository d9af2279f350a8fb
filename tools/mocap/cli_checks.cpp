#include "cli_checks.h"

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <string>

#include "mocap/take/limits.h"

namespace mocap::tool {
namespace {

// The whole text as a double, or NaN when it is not a number.
double Parse(const std::string& text) {
  double v = std::nan("");
  const char* begin = text.data() + (text.size() > 0 && text[0] == '+' ? 1 : 0);
  const auto r = std::from_chars(begin, text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size()) return std::nan("");
  return v;
}

CLI::Validator Make(const char* name, const char* expected, bool (*ok)(double)) {
  return CLI::Validator(
      [expected, ok](std::string& text) -> std::string {
        const double v = Parse(text);
        if (std::isfinite(v) && ok(v)) return "";
        return fmt::format("'{}' is not {}", text, expected);
      },
      name);
}

}  // namespace

const CLI::Validator& Finite() {
  static const CLI::Validator v = Make("NUMBER", "a finite number", [](double) { return true; });
  return v;
}

const CLI::Validator& FiniteNonNegative() {
  static const CLI::Validator v =
      Make("NUMBER>=0", "a finite number >= 0", [](double x) { return x >= 0.0; });
  return v;
}

const CLI::Validator& FinitePositive() {
  static const CLI::Validator v =
      Make("NUMBER>0", "a finite number > 0", [](double x) { return x > 0.0; });
  return v;
}

const CLI::Validator& FrameRate() {
  // take/limits.h's one range of frame rates, as every reader and writer holds.
  static const std::string expected = "a frame rate from " + FrameRateRangeText();
  static const CLI::Validator v =
      Make("HZ", expected.c_str(), [](double x) { return CheckFrameRate(x, "").ok(); });
  return v;
}

}  // namespace mocap::tool
