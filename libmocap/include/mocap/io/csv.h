// mocap's plain CSV layout for takes:
//
//   # frame_rate_hz: 120            (optional comment lines "# key: value" before the header)
//   frame,time_s,LASI_x,LASI_y,LASI_z,LASI_residual,RASI_x,...
//   0,0,12.5,-3,950.25,0.8,...
//
// One header row: `frame` (0-based frame number), `time_s` (= frame / rate), then per marker
// NAME_x, NAME_y, NAME_z in mm and optionally NAME_residual. A gap is an empty field or NaN
// (any spelling). Frames must be consecutive. The rate comes from the frame_rate_hz comment
// when present, else from the frame and time columns. Other comment lines are kept as the
// take's properties. Numbers are written in the shortest form that reads back to the same
// double, so CSV -> Take -> CSV is exact.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "mocap/take/take.h"

namespace mocap {

// A take read from a file, with the warnings for things that were odd but readable.
struct TakeRead {
  Take take;
  std::vector<std::string> warnings;
};

// `source` names the text in messages ("take.csv:12: ...").
Result<TakeRead> ParseCsv(std::string_view text, const std::string& source);
Result<TakeRead> ReadCsv(const std::string& path);

std::string FormatCsv(const Take& take);
// Written atomically (see atomic_file.h).
Status WriteCsv(const Take& take, const std::string& path);

}  // namespace mocap
