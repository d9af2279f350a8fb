// The reading options every subcommand takes: `--units m|cm|mm` for CSV inputs.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "mocap/io/take_file.h"

namespace mocap::tool {

// Adds --units to the subcommand; the flag's text lands in *units.
void AddReadOptions(CLI::App* sub, std::string* units);

// The options for ReadTake from the flags (units already checked by the flag's validator).
ReadTakeOptions ReadOptionsFromFlags(const std::string& units);

}  // namespace mocap::tool
