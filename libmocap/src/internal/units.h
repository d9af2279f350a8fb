// Length units of capture files to mm (not installed).
#pragma once

#include <algorithm>
#include <cctype>
#include <string>

namespace mocap::internal {

// mm per unit for "mm", "cm", "dm", "m" and "in" (any case); 1 with *known = false otherwise.
inline double LengthUnitToMm(std::string unit, bool* known) {
  std::transform(unit.begin(), unit.end(), unit.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  *known = true;
  if (unit == "mm") return 1.0;
  if (unit == "cm") return 10.0;
  if (unit == "dm") return 100.0;
  if (unit == "m") return 1000.0;
  if (unit == "in") return 25.4;
  *known = false;
  return 1.0;
}

}  // namespace mocap::internal
