// The reading options every subcommand takes: `--units m|cm|mm` for CSV inputs,
// `--bvh-unit-mm X` for BVH inputs and `--ignore-residuals` for C3D inputs.
#pragma once

#include <CLI/CLI.hpp>

#include "flag_values.h"

namespace mocap::tool {

// Adds --units, --bvh-unit-mm and --ignore-residuals to the subcommand; the flags land in
// *flags.
void AddReadOptions(CLI::App* sub, ReadFlags* flags);

}  // namespace mocap::tool
