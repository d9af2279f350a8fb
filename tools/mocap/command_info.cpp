// mocap info FILE [--json]: what a take holds (format, rate, frames, markers, gaps, analog).
#include <fmt/core.h>

#include <algorithm>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.h"
#include "json_text.h"
#include "mocap/io/output_files.h"
#include "mocap/io/take_file.h"
#include "output_plan.h"
#include "point_kinds.h"
#include "read_options.h"
#include "run_guard.h"
#include "take_info.h"

namespace mocap::tool {
namespace {

// The step the file stored the markers' coordinates in ("coordinate step 0.01 mm", or a
// range "0.001 to 0.01 mm"), or nothing when no marker has one.
std::string QuantumText(const Take& take) {
  double low = 0.0, high = 0.0;
  for (const Track& t : take.tracks) {
    if (!t.IsMarker() || !(t.quantum_mm > 0.0)) continue;
    low = low > 0.0 ? std::min(low, t.quantum_mm) : t.quantum_mm;
    high = std::max(high, t.quantum_mm);
  }
  if (!(low > 0.0)) return {};
  return low == high ? fmt::format("coordinate step {:g} mm", low)
                     : fmt::format("coordinate step {:g} to {:g} mm", low, high);
}

// The tables of markers and of the other points: valid frames, gaps, missing frames.
void PrintPointTables(const TakeInfo& info) {
  fmt::print("{:<24} {:>8} {:>6} {:>9} {:>12}\n", "marker", "valid", "gaps", "missing",
             "longest gap");
  for (const auto& m : info.markers) {
    fmt::print("{:<24} {:>8} {:>6} {:>9} {:>12}\n", m["name"].get<std::string>(),
               m["valid_frames"].get<int64_t>(), m["gaps"].get<int64_t>(),
               m["missing_frames"].get<int64_t>(), m["longest_gap_frames"].get<int64_t>());
  }
  if (!info.others.empty()) {
    fmt::print("{:<24} {:>8} {:>8} {:>6} {:>9} {:>12}\n", "not a marker", "kind", "valid", "gaps",
               "missing", "longest gap");
    for (const auto& m : info.others) {
      fmt::print("{:<24} {:>8} {:>8} {:>6} {:>9} {:>12}\n", m["name"].get<std::string>(),
                 m["kind"].get<std::string>(), m["valid_frames"].get<int64_t>(),
                 m["gaps"].get<int64_t>(), m["missing_frames"].get<int64_t>(),
                 m["longest_gap_frames"].get<int64_t>());
    }
  }
}

void PrintInfoText(const std::string& path, const TakeRead& read, const TakeInfo& info) {
  const Take& take = read.take;
  const int64_t frames = info.frames, first = info.first;
  // A take without frames has no first or last one: it says so, not "frames 1-0".
  const std::string span = frames > 0
                               ? fmt::format("{} frames ({}-{})", frames, first, first + frames - 1)
                               : std::string("no frames");
  fmt::print("{}: {} take, {} markers, {} at {:g} Hz, {:.3f} s, units {}\n", path,
             take.source_format, info.markers.size(), span, take.frame_rate_hz,
             static_cast<double>(frames) / take.frame_rate_hz, SourceUnits(take));
  if (!info.others.empty()) {
    fmt::print("not markers: {} points ({}), carried through as read\n", info.others.size(),
               NonMarkerCountsText(take));
  }
  if (info.analog_channels > 0)
    fmt::print("analog: {} channels at {:g} Hz\n", info.analog_channels, info.analog_rate);
  if (const std::string steps = QuantumText(take); !steps.empty()) fmt::print("{}\n", steps);
  PrintPointTables(info);
  for (const std::string& w : read.warnings) fmt::print("warning: {}\n", w);
}

int RunInfo(const std::string& path, bool json, const ReadFlags& units) {
  if (Result<FileIdentity> id = CheckInputFile(path); !id.ok()) {
    fmt::print(stderr, "mocap info: {}\n", id.status().message());
    return RefusalExitCode(id.status());
  }
  Result<TakeRead> read = ReadTake(path, ReadOptionsFromFlags(units));
  if (!read.ok()) {
    fmt::print(stderr, "mocap info: {}\n", read.status().ToString());
    return 1;
  }
  const TakeInfo info = DescribeTake(read->take);
  if (json) {
    fmt::print("{}\n", DumpJson(InfoJson(path, *read, info), 2));
    return 0;
  }
  PrintInfoText(path, *read, info);
  return 0;
}

}  // namespace

Command AddInfo(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto units = std::make_shared<ReadFlags>();
  CLI::App* sub = app.add_subcommand(
      "info", "Describe a take: format, rate, frames, markers, gaps, analog channels");
  sub->add_option("file", *path, "Take file (.c3d, .trc, .bvh, .csv)")->required();
  sub->add_flag("--json", *json, "Print JSON (schema in docs/reports.md)");
  AddReadOptions(sub, units.get());
  return [path, json, units] {
    return RunGuarded("mocap info", *path, [&] { return RunInfo(*path, *json, *units); });
  };
}

}  // namespace mocap::tool
