// Checks of numeric flags, shared by every subcommand: number_checks.h's rules as CLI11
// validators. CLI11's own NonNegativeNumber and PositiveNumber accept NaN and print their
// bound (DBL_MAX) with 309 digits; these refuse NaN and infinity and say what they expect
// in a few words.
#pragma once

#include <CLI/CLI.hpp>

namespace mocap::tool {

// A finite number.
const CLI::Validator& Finite();
// A finite number >= 0.
const CLI::Validator& FiniteNonNegative();
// A finite number > 0.
const CLI::Validator& FinitePositive();
// A frame rate: a finite number of Hz in (0, kMaxRateHz].
const CLI::Validator& FrameRate();

}  // namespace mocap::tool
