// The JSON of `mocap fit` (schema in docs/reports.md), shared by the command and the Python
// module (mocap.fit(...).to_dict()), so that both give the same record of a fit.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "mocap/fit/fit.h"
#include "mocap/take/take.h"

namespace mocap::tool {

// One marker's entry: its fit's figures and its pieces' curves; frames numbered from
// `base` (the file's number of the take's row 0).
nlohmann::ordered_json MarkerFitJson(const Track& track, const TrackFit& fit, int64_t base);

// The whole record: the input's name as given, its clock, the markers' entries (an array
// of MarkerFitJson) and the points that are not markers.
nlohmann::ordered_json FitJson(const std::string& input, const Take& take,
                               const nlohmann::ordered_json& markers);

}  // namespace mocap::tool
