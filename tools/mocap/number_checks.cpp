#include "number_checks.h"

#include <fmt/core.h>

#include <charconv>
#include <cmath>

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

bool Accepts(NumberRule rule, double x) {
  switch (rule) {
    case NumberRule::kFinite:
      return true;
    case NumberRule::kFiniteNonNegative:
      return x >= 0.0;
    case NumberRule::kFinitePositive:
      return x > 0.0;
    case NumberRule::kFrameRate:
      return CheckFrameRate(x, "").ok();  // take/limits.h's one range
  }
  return false;
}

std::string Expected(NumberRule rule) {
  switch (rule) {
    case NumberRule::kFinite:
      return "a finite number";
    case NumberRule::kFiniteNonNegative:
      return "a finite number >= 0";
    case NumberRule::kFinitePositive:
      return "a finite number > 0";
    case NumberRule::kFrameRate:
      return "a frame rate from " + FrameRateRangeText();
  }
  return "";
}

}  // namespace

const char* NumberRuleName(NumberRule rule) {
  switch (rule) {
    case NumberRule::kFinite:
      return "NUMBER";
    case NumberRule::kFiniteNonNegative:
      return "NUMBER>=0";
    case NumberRule::kFinitePositive:
      return "NUMBER>0";
    case NumberRule::kFrameRate:
      return "HZ";
  }
  return "";
}

std::string CheckNumberText(NumberRule rule, const std::string& text) {
  const double v = Parse(text);
  if (std::isfinite(v) && Accepts(rule, v)) return "";
  return fmt::format("'{}' is not {}", text, Expected(rule));
}

}  // namespace mocap::tool
