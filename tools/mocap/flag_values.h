// The values of the flags several commands share, as plain structs: what the command line
// parsed (fit_flags.h and read_options.h add the flags to a CLI11 subcommand) and what the
// viewer and the jobs read, without any CLI11 type.
#pragma once

#include <optional>
#include <string>

#include "mocap/fit/fit.h"
#include "mocap/io/take_file.h"

namespace mocap::tool {

// --tolerance-mm and --max-gap-s: a flag not given is an empty optional, so the options' own
// defaults (or a clean --config) stand.
struct FitFlags {
  std::optional<double> tolerance_mm;
  std::optional<double> max_gap_s;

  // The flags given, written over `options`.
  void ApplyTo(FitOptions* options) const;
};

// --units (a CSV input's units; empty: the file's), --bvh-unit-mm (one BVH unit in mm;
// 0: not given, 10) and --ignore-residuals (C3D samples flagged invalid read as valid).
struct ReadFlags {
  std::string units;
  double bvh_unit_mm = 0.0;
  bool ignore_residuals = false;
};

// The options for ReadTake from the flags (already checked by the flags' validators).
ReadTakeOptions ReadOptionsFromFlags(const ReadFlags& flags);

}  // namespace mocap::tool
