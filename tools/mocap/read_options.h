// The reading options every subcommand takes: `--units m|cm|mm` for CSV inputs and
// `--bvh-unit-mm X` for BVH inputs.
#pragma once

#include <CLI/CLI.hpp>

#include "flag_values.h"

namespace mocap::tool {

// Adds --units and --bvh-unit-mm to the subcommand; the flags land in *flags.
void AddReadOptions(CLI::App* sub, ReadFlags* flags);

}  // namespace mocap::tool
