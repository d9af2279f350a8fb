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

// Lines 1 to 5: "Trajectories", the frame rate, the marker labels, "Frame,Sub Frame,X,Y,Z,..."
// and the units row.
struct ViconHeader {
  double rate = 0.0;
  std::vector<std::string> labels;
  std::string units_name;
  double to_mm = 1.0;
};

// The rows of the Trajectories section, one frame each.
struct ViconRows {
  std::vector<double> coords;              // per frame, per marker: x, y, z (mm)
  std::vector<internal::DigitStep> steps;  // each marker's printed step
  int64_t first_frame = 0;
  int64_t frames = 0;
};

// Lines 1 to 4.
Status ReadViconLabels(internal::TextLines& lines, const std::string& source, ViconHeader* h) {
  std::string_view line;
  if (!lines.Next(&line) || internal::SplitTrimmed(line, ',')[0] != "Trajectories") {
    return LineError(source, 1, "expected 'Trajectories' (a Vicon Nexus CSV export)");
  }
  if (!lines.Next(&line)) return LineError(source, 2, "expected the frame rate");
  const std::optional<double> rate = ParseFiniteDouble(internal::SplitTrimmed(line, ',')[0]);
  if (!rate || *rate <= 0.0) return LineError(source, 2, "expected a positive frame rate in Hz");
  if (!(*rate >= 1e-3 && *rate <= 1e6))
    return LineError(source, 2, "expected a frame rate from 0.001 Hz to 1e6 Hz");
  h->rate = *rate;
  if (!lines.Next(&line)) return LineError(source, 3, "expected the marker labels");
  const std::vector<std::string_view> label_fields = internal::SplitTrimmed(line, ',');
  for (size_t i = 2; i < label_fields.size(); ++i) {
    if (label_fields[i].empty()) continue;
    if ((i - 2) % 3 != 0) {
      return LineError(source, 3,
                       "field " + std::to_string(i + 1) + ": label '" +
                           std::string(label_fields[i]) + "' is not over an X column");
    }
    h->labels.push_back(std::string(label_fields[i]));
  }
  if (!lines.Next(&line)) return LineError(source, 4, "expected 'Frame,Sub Frame,X,Y,Z,...'");
  const std::vector<std::string_view> axes = internal::SplitTrimmed(line, ',');
  if (axes.size() < 2 || axes[0] != "Frame" || axes[1] != "Sub Frame") {
    return LineError(source, 4, "expected 'Frame,Sub Frame,X,Y,Z,...'");
  }
  return Status::Ok();
}

// Line 5, the units row (the caller's units, when set, over it).
Status ReadViconUnits(internal::TextLines& lines, const std::string& source,
                      const CsvReadOptions& options, ViconHeader* h,
                      std::vector<std::string>* warnings) {
  std::string_view line;
  if (!lines.Next(&line)) return LineError(source, 5, "expected the units row");
  const std::vector<std::string_view> units = internal::SplitTrimmed(line, ',');
  h->to_mm = 1.0;
  h->units_name = units.size() > 2 ? std::string(units[2]) : "mm";
  if (options.units) {
    if (ParseCsvUnits(h->units_name) != options.units) {
      warnings->push_back(source + ":5: the units row says '" + h->units_name +
                          "' but the coordinates were read as " + CsvUnitsName(*options.units) +
                          " as asked");
    }
    h->units_name = CsvUnitsName(*options.units);
    h->to_mm = MmPerUnit(*options.units);
  } else if (units.size() > 2) {
    bool known = true;
    h->to_mm = internal::LengthUnitToMm(h->units_name, &known);
    if (!known)
      warnings->push_back(source + ":5: unknown units '" + h->units_name + "'; taking mm");
  }
  return Status::Ok();
}

Status ReadViconRows(internal::TextLines& lines, std::string_view text, const std::string& source,
                     const ViconHeader& h, ViconRows* rows) {
  const size_t markers = h.labels.size();
  rows->steps.resize(markers);
  std::string_view line;
  while (lines.Next(&line)) {
    const std::vector<std::string_view> f = internal::SplitTrimmed(line, ',');
    if (f.size() == 1 && f[0].empty()) break;  // a blank line ends the section
    const std::optional<double> frame = ParseFiniteDouble(f[0]);
    if (!frame || *frame != std::floor(*frame) || std::abs(*frame) > 1e9) {
      return LineError(
          source, lines.number(),
          "field 1 (Frame): expected a frame number, found '" + std::string(f[0]) + "'");
    }
    if (rows->frames == 0) rows->first_frame = static_cast<int64_t>(*frame);
    if (static_cast<int64_t>(*frame) != rows->first_frame + rows->frames) {
      return LineError(source, lines.number(),
                       "field 1 (Frame): expected frame " +
                           std::to_string(rows->first_frame + rows->frames) + ", found " +
                           std::string(f[0]));
    }
    for (size_t m = 0; m < markers; ++m) {
      double xyz[3];
      if (const std::optional<std::string> e = internal::ParseMarkerFields(
              f, 2 + 3 * m, h.to_mm, h.labels[m], xyz, &rows->steps[m], text.data())) {
        return LineError(source, lines.number(), *e);
      }
      rows->coords.insert(rows->coords.end(), xyz, xyz + 3);
    }
    ++rows->frames;
  }
  return Status::Ok();
}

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
  ViconHeader h;
  if (Status s = ReadViconLabels(lines, source, &h); !s.ok()) return s;
  if (Status s = ReadViconUnits(lines, source, options, &h, &out.warnings); !s.ok()) return s;
  ViconRows rows;
  if (Status s = ReadViconRows(lines, text, source, h, &rows); !s.ok()) return s;

  const size_t markers = h.labels.size();
  Take& take = out.take;
  take.source_format = "Vicon CSV";
  take.frame_rate_hz = h.rate;
  take.frame_number_base = 1;
  take.first_frame = rows.first_frame - 1;
  take.properties.emplace_back("units", h.units_name);
  for (size_t m = 0; m < markers; ++m) {
    Track t;
    t.name = h.labels[m];
    t.quantum_mm = rows.steps[m].Mm(h.to_mm);
    t.positions_mm.resize(rows.frames, 3);
    for (int64_t i = 0; i < rows.frames; ++i) {
      const double* v = &rows.coords[(static_cast<size_t>(i) * markers + m) * 3];
      t.positions_mm.row(i) << v[0], v[1], v[2];
    }
    take.tracks.push_back(std::move(t));
  }
  return out;
}

}  // namespace mocap
