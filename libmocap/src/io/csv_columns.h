// The columns of a CSV header (not installed): which field is the frame, the time and each
// marker's x, y, z, for the layouts csv.h lists.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocap/status.h"

namespace mocap::internal {

// The layouts accepted, for the message about a header that is none of them.
extern const char kCsvLayouts[];

// One marker's field indices (0-based).
struct CsvMarkerColumns {
  std::string name;
  size_t xyz[3] = {0, 0, 0};
  std::optional<size_t> residual;     // NAME_residual
  std::optional<size_t> homogeneous;  // NAME[3]
};

struct CsvColumns {
  std::optional<size_t> frame;  // the frame column, if any
  std::optional<size_t> index;  // an unnamed first column (a row index), ignored
  size_t time = 0;
  std::vector<std::string> names;  // every header field, trimmed and unquoted
  std::vector<CsvMarkerColumns> markers;
  // True when the markers are spelled NAME[0] NAME[1] NAME[2] (Kinetics Toolkit: metres).
  bool kinetics = false;
};

// A field without its surrounding spaces and, when it is quoted, its quotes.
std::string_view CsvField(std::string_view field);

// The columns of the header `fields` (split on commas, not yet trimmed), or a parse error
// naming `source`:`line`.
Result<CsvColumns> ParseCsvColumns(const std::vector<std::string_view>& fields,
                                   const std::string& source, size_t line);

}  // namespace mocap::internal
