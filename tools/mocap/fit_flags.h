// The fit's flags that fit, edit and clean share: --tolerance-mm and --max-gap-s, each
// with the command's own help text. A flag not given is an empty optional, so the
// options' own defaults (or a clean --config) stand.
#pragma once

#include <CLI/CLI.hpp>

#include "flag_values.h"

namespace mocap::tool {

struct FitFlagHelp {
  const char* tolerance_mm;
  const char* max_gap_s;
};

void AddFitFlags(CLI::App* sub, FitFlags* flags, const FitFlagHelp& help);

}  // namespace mocap::tool
