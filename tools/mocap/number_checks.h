// The rules of the numeric flags, as plain functions: the command line's validators
// (cli_checks.h) and the Python module's argument checks both apply them, so the module
// needs no CLI11 type. A number must be finite (NaN and infinity are refused), and the
// message says what was expected in a few words ("'-1' is not a finite number >= 0").
#pragma once

#include <string>

namespace mocap::tool {

enum class NumberRule {
  kFinite,             // a finite number
  kFiniteNonNegative,  // a finite number >= 0
  kFinitePositive,     // a finite number > 0
  kFrameRate,          // a frame rate: finite Hz within take/limits.h's range
};

// The rule's short name for --help ("NUMBER>=0", "HZ").
const char* NumberRuleName(NumberRule rule);

// "" when the whole of `text` is a number the rule accepts, else "'TEXT' is not EXPECTED".
std::string CheckNumberText(NumberRule rule, const std::string& text);

}  // namespace mocap::tool
