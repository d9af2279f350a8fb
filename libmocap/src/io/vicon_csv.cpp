#include "mocap/io/vicon_csv.h"

#include <cmath>
#include <limits>
#include <optional>

#include "internal/number_text.h"
#include "internal/text_lines.h"
#include "internal/units.h"

namespace mocap {

using internal::LineError;
namespace {

using internal::ParseFiniteDouble;

}  // namespace

bool LooksLikeViconCsv(std::string_view text) {
  internal::TextLines lines(text);
  std::string_view first;
  return lines.Next(&first) && internal::SplitTrimmed(first, ',')[0] == "Trajectories";
}

Result<TakeRead> ParseViconCsv(std::string_view text, const std::string& source) {
  return ParseViconCsv(text, source, CsvReadOptions{});
}

Result<TakeRead> ParseViconCsv(std::string_view text, const std::string& source,
                               const CsvReadOptions& options) {
  TakeRead out;
  internal::TextLines lines(text);
  std::string_view line;
  if (!lines.Next(&line) || internal::SplitTrimmed(line, ',')[0] != "Trajectories") {
    return LineError(source, 1, "expected 'Trajectories' (a Vicon Nexus CSV export)");
  }
  if (!lines.Next(&line)) return LineError(source, 2, "expected the frame rate");
  const std::optional<double> rate = ParseFiniteDouble(internal::SplitTrimmed(line, ',')[0]);
  if (!rate || *rate <= 0.0) return LineError(source, 2, "expected a positive frame rate in Hz");
  if (!(*rate >= 1e-3 && *rate <= 1e6))
    return LineError(source, 2, "expected a frame rate from 0.001 Hz to 1e6 Hz");
  if (!lines.Next(&line)) return LineError(source, 3, "expected the marker labels");
  const std::vector<std::string_view> label_fields = internal::SplitTrimmed(line, ',');
  std::vector<std::string> labels;
  for (size_t i = 2; i < label_fields.size(); ++i) {
    if (label_fields[i].empty()) continue;
    if ((i - 2) % 3 != 0) {
      return LineError(source, 3,
                       "field " + std::to_string(i + 1) + ": label '" +
                           std::string(label_fields[i]) + "' is not over an X column");
    }
    labels.push_back(std::string(label_fields[i]));
  }
  if (!lines.Next(&line)) return LineError(source, 4, "expected 'Frame,Sub Frame,X,Y,Z,...'");
  const std::vector<std::string_view> axes = internal::SplitTrimmed(line, ',');
  if (axes.size() < 2 || axes[0] != "Frame" || axes[1] != "Sub Frame") {
    return LineError(source, 4, "expected 'Frame,Sub Frame,X,Y,Z,...'");
  }
  if (!lines.Next(&line)) return LineError(source, 5, "expected the units row");
  const std::vector<std::string_view> units = internal::SplitTrimmed(line, ',');
  double to_mm = 1.0;
  std::string units_name = units.size() > 2 ? std::string(units[2]) : "mm";
  if (options.units) {
    if (ParseCsvUnits(units_name) != options.units) {
      out.warnings.push_back(source + ":5: the units row says '" + units_name +
                             "' but the coordinates were read as " + CsvUnitsName(*options.units) +
                             " as asked");
    }
    units_name = CsvUnitsName(*options.units);
    to_mm = MmPerUnit(*options.units);
  } else if (units.size() > 2) {
    bool known = true;
    to_mm = internal::LengthUnitToMm(units_name, &known);
    if (!known)
      out.warnings.push_back(source + ":5: unknown units '" + units_name + "'; taking mm");
  }

  const size_t markers = labels.size();
  std::vector<double> coords;
  std::vector<internal::DigitStep> steps(markers);  // each marker's printed step
  int64_t first_frame = 0, frames = 0;
  while (lines.Next(&line)) {
    const std::vector<std::string_view> f = internal::SplitTrimmed(line, ',');
    if (f.size() == 1 && f[0].empty()) break;  // a blank line ends the section
    const std::optional<double> frame = ParseFiniteDouble(f[0]);
    if (!frame || *frame != std::floor(*frame) || std::abs(*frame) > 1e9) {
      return LineError(
          source, lines.number(),
          "field 1 (Frame): expected a frame number, found '" + std::string(f[0]) + "'");
    }
    if (frames == 0) first_frame = static_cast<int64_t>(*frame);
    if (static_cast<int64_t>(*frame) != first_frame + frames) {
      return LineError(source, lines.number(),
                       "field 1 (Frame): expected frame " + std::to_string(first_frame + frames) +
                           ", found " + std::string(f[0]));
    }
    for (size_t m = 0; m < markers; ++m) {
      double xyz[3];
      if (const std::optional<std::string> e = internal::ParseMarkerFields(
              f, 2 + 3 * m, to_mm, labels[m], xyz, &steps[m], text.data())) {
        return LineError(source, lines.number(), *e);
      }
      coords.insert(coords.end(), xyz, xyz + 3);
    }
    ++frames;
  }
  Take& take = out.take;
  take.source_format = "Vicon CSV";
  take.frame_rate_hz = *rate;
  take.frame_number_base = 1;
  take.first_frame = first_frame - 1;
  take.properties.emplace_back("units", units_name);
  for (size_t m = 0; m < markers; ++m) {
    Track t;
    t.name = labels[m];
    t.quantum_mm = steps[m].Mm(to_mm);
    t.positions_mm.resize(frames, 3);
    for (int64_t i = 0; i < frames; ++i) {
      const double* v = &coords[(static_cast<size_t>(i) * markers + m) * 3];
      t.positions_mm.row(i) << v[0], v[1], v[2];
    }
    take.tracks.push_back(std::move(t));
  }
  return out;
}

}  // namespace mocap
