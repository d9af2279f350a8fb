#include "cli_checks.h"

#include <string>

#include "number_checks.h"

namespace mocap::tool {
namespace {

CLI::Validator Make(NumberRule rule) {
  return CLI::Validator(
      [rule](std::string& text) -> std::string { return CheckNumberText(rule, text); },
      NumberRuleName(rule));
}

}  // namespace

const CLI::Validator& Finite() {
  static const CLI::Validator v = Make(NumberRule::kFinite);
  return v;
}

const CLI::Validator& FiniteNonNegative() {
  static const CLI::Validator v = Make(NumberRule::kFiniteNonNegative);
  return v;
}

const CLI::Validator& FinitePositive() {
  static const CLI::Validator v = Make(NumberRule::kFinitePositive);
  return v;
}

const CLI::Validator& FrameRate() {
  static const CLI::Validator v = Make(NumberRule::kFrameRate);
  return v;
}

}  // namespace mocap::tool
