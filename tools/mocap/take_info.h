// What `mocap info` says of a take, shared by the command and the Python module's
// Take.info(): the per-point gap figures and the `mocap info --json` object (schema in
// docs/reports.md).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "mocap/io/take_file.h"

namespace mocap::tool {

struct TakeInfo {
  int64_t frames = 0;
  int64_t first = 0;  // the first frame's number
  int analog_channels = 0;
  double analog_rate = 0.0;
  nlohmann::ordered_json markers = nlohmann::ordered_json::array();
  nlohmann::ordered_json others = nlohmann::ordered_json::array();  // the points not markers
};

TakeInfo DescribeTake(const Take& take);

// The units the source file stated ("mm" when it said nothing).
std::string SourceUnits(const Take& take);

// `mocap info --json`: `path` as given, the read's warnings listed.
nlohmann::ordered_json InfoJson(const std::string& path, const TakeRead& read,
                                const TakeInfo& info);

}  // namespace mocap::tool
