// The cleanup options as files and manifests give them (JSON), shared by `mocap clean
// --config`, `mocap batch --config` and a manifest entry's "options".
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "mocap/clean/clean.h"
#include "mocap/status.h"

namespace mocap::tool {

// The cleanup options from a JSON object (a --config file, or a manifest entry's
// "options"): tolerance_mm, max_gap_s, rate_hz, outlier_sigmas, remove_outliers,
// sharp_turn_deg, mostly_missing_fraction, repair_swaps, cut_track_jumps, donors (marker
// name -> donor names; the names are checked against the take when it is cleaned, errors
// naming `where`). Unknown keys are errors naming `where`.
Status ApplyCleanOptionsJson(const nlohmann::json& j, const std::string& where,
                             CleanOptions* options);
// The same from a --config file; errors name the file.
Status ReadCleanOptionsFile(const std::string& path, CleanOptions* options);
// The options as the report's "options" object.
nlohmann::ordered_json CleanOptionsJson(const CleanOptions& options);

}  // namespace mocap::tool
