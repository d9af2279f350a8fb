#include "read_options.h"

namespace mocap::tool {

void AddReadOptions(CLI::App* sub, std::string* units) {
  sub->add_option("--units", *units,
                  "Units of a CSV input's coordinates: m, cm or mm (default: the file's, else mm)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            return ParseCsvUnits(text) ? "" : "'" + text + "' is not a unit: expected m, cm or mm";
          },
          "m|cm|mm"));
}

ReadTakeOptions ReadOptionsFromFlags(const std::string& units) {
  ReadTakeOptions options;
  if (!units.empty()) options.csv_units = ParseCsvUnits(units);
  return options;
}

}  // namespace mocap::tool
