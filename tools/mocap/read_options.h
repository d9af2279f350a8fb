// The reading options every subcommand takes: `--units m|cm|mm` for CSV inputs and
// `--bvh-unit-mm X` for BVH inputs.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "mocap/io/take_file.h"

namespace mocap::tool {

struct ReadFlags {
  std::string units;         // --units: a CSV input's units; empty: the file's
  double bvh_unit_mm = 0.0;  // --bvh-unit-mm: one BVH unit in mm; 0: not given (10)
};

// Adds --units and --bvh-unit-mm to the subcommand; the flags land in *flags.
void AddReadOptions(CLI::App* sub, ReadFlags* flags);

// The options for ReadTake from the flags (already checked by the flags' validators).
ReadTakeOptions ReadOptionsFromFlags(const ReadFlags& flags);

}  // namespace mocap::tool
