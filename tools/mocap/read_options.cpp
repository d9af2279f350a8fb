#include "read_options.h"

#include <cmath>

#include "mocap/io/bvh.h"
#include "mocap/take/limits.h"

namespace mocap::tool {

void AddReadOptions(CLI::App* sub, ReadFlags* flags) {
  sub->add_option("--units", flags->units,
                  "Units of a CSV input's coordinates: m, cm or mm (default: the file's, else mm)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            return ParseCsvUnits(text) ? "" : "'" + text + "' is not a unit: expected m, cm or mm";
          },
          "m|cm|mm"));
  sub->add_option("--bvh-unit-mm", flags->bvh_unit_mm,
                  "One unit of a BVH input in mm (default 10; CMU's skeletons: about 56.444)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            const char* start = text.c_str();
            char* end = nullptr;
            const double v = std::strtod(start, &end);
            if (end == start || *end != '\0' || !std::isfinite(v) || !(v >= kMinBvhUnitMm) ||
                !(v <= kMaxBvhUnitMm)) {
              return "'" + text +
                     "' is not a BVH unit: expected a finite number of mm above 0, from 1e-6 to "
                     "1e6 (a micrometre to a kilometre per unit)";
            }
            return "";
          },
          "MM>0"));
  sub->add_flag("--ignore-residuals", flags->ignore_residuals,
                "C3D: read samples a negative residual flags invalid as valid when their "
                "coordinates are not (0, 0, 0)");
}

ReadTakeOptions ReadOptionsFromFlags(const ReadFlags& flags) {
  ReadTakeOptions options;
  if (!flags.units.empty()) options.csv_units = ParseCsvUnits(flags.units);
  if (flags.bvh_unit_mm > 0.0) options.bvh_unit_mm = flags.bvh_unit_mm;
  options.ignore_residuals = flags.ignore_residuals;
  return options;
}

}  // namespace mocap::tool
