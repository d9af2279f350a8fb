#include "mocap/io/csv.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>

#include "csv_columns.h"
#include "internal/number_text.h"
#include "internal/text_lines.h"
#include "io/text_take_reader.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/vicon_csv.h"
#include "mocap/take/limits.h"

namespace mocap {

using internal::LineError;
using internal::Quote;
namespace {

using internal::AppendShortest;
using internal::CsvField;
using internal::IsNanText;
using internal::ParseFiniteDouble;
using internal::TrimSpaces;

constexpr char kRateKey[] = "frame_rate_hz";
constexpr char kUnitsKey[] = "units";
constexpr char kOffsetKey[] = "csv.time_offset_s";
constexpr char kPointKindKey[] = "point_kind";
constexpr char kCaptureSigmaKey[] = "capture_sigma_mm";  // "# capture_sigma_mm: 0.15 LASI"
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Bounds that keep every number the reader derives (times, frame numbers, sizes) finite,
// exact in a double and far from overflow.
constexpr double kMinRateHz = kMinFrameRateHz;
constexpr double kMaxRateHz = kMaxFrameRateHz;
// |first frame number| and |first time / step|
constexpr double kMaxFrames = static_cast<double>(kMaxFirstFrame);

// Nine significant digits, for messages; 0 for |x| below `zero` (rounding residue).
std::string Num(double x, double zero = 0.0) {
  if (std::abs(x) < zero) x = 0.0;
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.9g", x);
  return buffer;
}

// The rows of the file as read, before they are laid on the frame grid.
struct Rows {
  std::vector<int64_t> frames;  // empty without a frame column
  std::vector<double> times;
  std::vector<size_t> lines;
  std::vector<double> values;  // per row, per marker: x, y, z (mm), then the residual if any
  std::vector<internal::DigitStep> steps;  // each marker's printed step
  size_t size() const { return times.size(); }
};

// The time origin of the grid of `step`: the first row's time, unless that row is the odd
// one out; then the median of t_i - i * step, which one bad row cannot move.
double GridOrigin(const std::vector<double>& times, double step, double tolerance_steps) {
  if (times.size() <= 2) return times.front();
  std::vector<double> origins(times.size());
  for (size_t i = 0; i < times.size(); ++i) origins[i] = times[i] - static_cast<double>(i) * step;
  const size_t middle = (origins.size() - 1) / 2;
  std::nth_element(origins.begin(), origins.begin() + static_cast<long>(middle), origins.end());
  const double median = origins[middle];
  return std::abs(times.front() - median) <= tolerance_steps * step ? times.front() : median;
}

// The first row whose time is farther than `tolerance_steps` from the grid of `rate` through
// `origin`, or rows.size().
size_t FirstRowOffGrid(const std::vector<double>& times, double rate, double origin,
                       double tolerance_steps) {
  for (size_t i = 0; i < times.size(); ++i) {
    const double expected = origin + static_cast<double>(i) / rate;
    if (!(std::abs(times[i] - expected) * rate <= tolerance_steps)) return i;
  }
  return times.size();
}

// The largest distance of a row's time from the grid of `rate` through its origin, in steps.
double MaxDeviationSteps(const std::vector<double>& times, double rate, double tolerance_steps) {
  const double origin = GridOrigin(times, 1.0 / rate, tolerance_steps);
  double worst = 0.0;
  for (size_t i = 0; i < times.size(); ++i) {
    worst = std::max(worst, std::abs(times[i] - (origin + static_cast<double>(i) / rate)) * rate);
  }
  return worst;
}

// The rate of the time column: 1 / its step, snapped to a whole number of Hz, else of
// 0.01 Hz, when the rows fit that grid as well as the step's own (to twice the rounding of
// the printed times): 119.88 Hz stays 119.88 Hz, 1/120 s printed to six decimals is 120 Hz.
Result<double> RateFromTimes(const Rows& rows, const std::string& source, size_t header_line,
                             const std::string& time_field, double tolerance_steps) {
  const size_t n = rows.size();
  if (n < 2) {
    return LineError(source, header_line,
                     "cannot tell the frame rate from fewer than two rows; add a line "
                     "'# frame_rate_hz: R' before the header");
  }
  std::vector<double> steps(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) steps[i] = rows.times[i + 1] - rows.times[i];
  const size_t middle = (steps.size() - 1) / 2;  // the lower median
  std::nth_element(steps.begin(), steps.begin() + static_cast<long>(middle), steps.end());
  double step = steps[middle];
  if (!(step > 0.0)) {
    return LineError(source, rows.lines[1], time_field + ": times must increase from row to row");
  }
  // First to last is the most precise estimate, unless the first or the last row is off.
  const double span = (rows.times.back() - rows.times.front()) / static_cast<double>(n - 1);
  if (std::abs(span - step) <= tolerance_steps * step) step = span;
  const double rate = 1.0 / step;
  if (!(rate >= kMinRateHz && rate <= kMaxRateHz)) {
    return LineError(source, rows.lines[1],
                     time_field + ": a time step of " + Num(step) + " s is a rate of " + Num(rate) +
                         " Hz; rates from 0.001 Hz to 1e6 Hz are accepted");
  }
  const double own = MaxDeviationSteps(rows.times, rate, tolerance_steps);
  for (const double snapped : {std::round(rate), std::round(rate * 100.0) / 100.0}) {
    if (snapped > 0.0 &&
        MaxDeviationSteps(rows.times, snapped, tolerance_steps) <= 2.0 * own + 1e-6) {
      return snapped;
    }
  }
  return rate;
}

}  // namespace

std::optional<CsvUnits> ParseCsvUnits(std::string_view text) {
  std::string unit(TrimSpaces(text));
  std::transform(unit.begin(), unit.end(), unit.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (unit == "mm") return CsvUnits::kMillimetres;
  if (unit == "cm") return CsvUnits::kCentimetres;
  if (unit == "m") return CsvUnits::kMetres;
  return std::nullopt;
}

const char* CsvUnitsName(CsvUnits units) {
  switch (units) {
    case CsvUnits::kMillimetres:
      return "mm";
    case CsvUnits::kCentimetres:
      return "cm";
    case CsvUnits::kMetres:
      return "m";
  }
  return "mm";
}

double MmPerUnit(CsvUnits units) {
  switch (units) {
    case CsvUnits::kMillimetres:
      return 1.0;
    case CsvUnits::kCentimetres:
      return 10.0;
    case CsvUnits::kMetres:
      return 1000.0;
  }
  return 1.0;
}

Status CsvReadOptions::Validate() const {
  if (!(time_tolerance_steps > 0.0 && time_tolerance_steps < 0.5)) {
    return {ErrorCode::kInvalidArgument,
            "CsvReadOptions::time_tolerance_steps must be in (0, 0.5), is " +
                Num(time_tolerance_steps)};
  }
  return Status::Ok();
}

namespace {

using CsvReader = internal::TextTakeReader;

// What the comment lines before the header say.
struct CsvComments {
  std::optional<double> rate;
  std::optional<CsvUnits> units;
  std::optional<size_t> units_property;  // where the units comment's property is
  struct KindLine {
    PointKind kind;
    std::string name;
    size_t line;
  };
  std::vector<KindLine> kind_lines;  // "# point_kind: moment LHipMoment"
  struct SigmaLine {
    double sigma_mm;
    std::string name;
    size_t line;
  };
  std::vector<SigmaLine> sigma_lines;  // see Track::capture_sigma_mm
};

// The name after the first word of a comment's value ("moment LHipMoment"), or nothing.
std::string NameAfterSpace(const std::string& value, size_t space) {
  return std::string(space == std::string::npos
                         ? std::string_view()
                         : TrimSpaces(std::string_view(value).substr(space)));
}

Result<double> RateComment(const CsvReader& r, const std::string& value) {
  const std::optional<double> rate = ParseFiniteDouble(value);
  if (!rate || *rate <= 0.0) {
    return LineError(
        r.source, r.lines.number(),
        "expected a positive frame rate after '# frame_rate_hz:', found " + Quote(value));
  }
  if (!(*rate >= kMinRateHz && *rate <= kMaxRateHz)) {
    return LineError(
        r.source, r.lines.number(),
        "expected a frame rate from 0.001 Hz to 1e6 Hz after '# frame_rate_hz:', found " +
            Quote(value));
  }
  return *rate;
}

Status PointKindComment(const CsvReader& r, const std::string& value, CsvComments* c) {
  const size_t space = value.find(' ');
  const std::optional<PointKind> kind = ParsePointKind(value.substr(0, space));
  const std::string name = NameAfterSpace(value, space);
  if (!kind || *kind == PointKind::kMarker || name.empty()) {
    return LineError(
        r.source, r.lines.number(),
        "expected a kind (angle, force, moment, power, scalar, reaction or other) and "
        "a column name after '# point_kind:', as in '# point_kind: moment LHipMoment', "
        "found " +
            Quote(value));
  }
  c->kind_lines.push_back({*kind, name, r.lines.number()});
  return Status::Ok();
}

// Written by a cleanup; a line that does not parse is ignored with a warning (the
// coordinates are fine without it).
void CaptureSigmaComment(CsvReader& r, const std::string& value, CsvComments* c) {
  const size_t space = value.find(' ');
  const std::optional<double> sigma = ParseFiniteDouble(std::string_view(value).substr(0, space));
  const std::string name = NameAfterSpace(value, space);
  if (!sigma || *sigma < 0.0 || *sigma > kMaxCaptureSigmaMm || name.empty()) {
    r.Warn(r.lines.number(),
           "expected a noise sigma in mm (0 to 1000) and a marker name after "
           "'# capture_sigma_mm:', as in "
           "'# capture_sigma_mm: 0.15 LASI', found " +
               Quote(value) + "; ignored");
  } else {
    c->sigma_lines.push_back({*sigma, name, r.lines.number()});
  }
}

// One "# key: value" line before the header.
Status ReadCsvComment(CsvReader& r, const std::string& key, const std::string& value,
                      CsvComments* c) {
  Take& take = r.out.take;
  if (key == kRateKey) {
    const Result<double> rate = RateComment(r, value);
    if (!rate.ok()) return rate.status();
    c->rate = *rate;
  } else if (key == kUnitsKey) {
    c->units = ParseCsvUnits(value);
    if (!c->units) {
      return LineError(r.source, r.lines.number(),
                       "expected mm, cm or m after '# units:', found " + Quote(value));
    }
    c->units_property = take.properties.size();
    take.properties.emplace_back(key, CsvUnitsName(*c->units));
  } else if (key == kPointKindKey) {
    return PointKindComment(r, value, c);
  } else if (key == kCaptureSigmaKey) {
    CaptureSigmaComment(r, value, c);
  } else if (key != kOffsetKey) {  // the offset is the time column's, found again below
    take.properties.emplace_back(key, value);
  }
  return Status::Ok();
}

// Comments before the header; `*header` receives the header line.
Status ReadCsvComments(CsvReader& r, CsvComments* c, std::string_view* header) {
  std::string_view line;
  bool have_header = false;
  while (r.lines.Next(&line)) {
    const std::string_view trimmed = TrimSpaces(line);
    if (trimmed.empty()) continue;
    if (trimmed.front() != '#') {
      have_header = true;
      break;
    }
    std::string_view comment = TrimSpaces(trimmed.substr(1));
    const size_t colon = comment.find(':');
    const std::string key(TrimSpaces(comment.substr(0, colon)));
    const std::string value(
        colon == std::string_view::npos ? "" : TrimSpaces(comment.substr(colon + 1)));
    if (Status s = ReadCsvComment(r, key, value, c); !s.ok()) return s;
  }
  if (!have_header) {
    return LineError(r.source, r.lines.number(),
                     "expected a header row 'frame,time_s,...', found none");
  }
  *header = line;
  return Status::Ok();
}

// The units: the caller's, else the file's, else metres for Kinetics Toolkit, else mm.
CsvUnits ChooseCsvUnits(CsvReader& r, const CsvReadOptions& options, bool kinetics,
                        size_t header_line, CsvComments* c) {
  std::optional<CsvUnits>& file_units = c->units;
  Take& take = r.out.take;
  if (kinetics && !file_units) file_units = CsvUnits::kMetres;
  const CsvUnits units = options.units.value_or(file_units.value_or(CsvUnits::kMillimetres));
  if (options.units && file_units && *options.units != *file_units) {
    r.Warn(header_line, std::string("the file's coordinates are in ") + CsvUnitsName(*file_units) +
                            " but were read as " + CsvUnitsName(units) + " as asked");
  }
  if (c->units_property) {
    take.properties[*c->units_property].second = CsvUnitsName(units);
  } else if (options.units || file_units) {
    take.properties.emplace_back(kUnitsKey, CsvUnitsName(units));
  }
  return units;
}

// Columns that point_kind lines name are not markers: their numbers are kept as they are
// (degrees, N, Nmm, W), whatever the units.
std::vector<PointKind> ColumnKinds(CsvReader& r, const internal::CsvColumns& columns,
                                   const CsvComments& c, size_t header_line) {
  std::vector<PointKind> kinds(columns.markers.size(), PointKind::kMarker);
  for (const CsvComments::KindLine& k : c.kind_lines) {
    bool found = false;
    for (size_t m = 0; m < columns.markers.size(); ++m) {
      if (columns.markers[m].name == k.name) kinds[m] = k.kind, found = true;
    }
    if (!found) {
      r.Warn(k.line, "'# point_kind:' names " + Quote(k.name) +
                         ", which no column of the header (line " + std::to_string(header_line) +
                         ") has");
    }
  }
  return kinds;
}

// The n-th line naming a marker is the n-th marker column of that name (the writer puts
// one line per marker, in column order).
std::vector<double> ColumnSigmas(CsvReader& r, const internal::CsvColumns& columns,
                                 const std::vector<PointKind>& kinds, const CsvComments& c,
                                 size_t header_line) {
  std::vector<double> sigmas(columns.markers.size(), 0.0);
  std::map<std::string, size_t> sigma_lines_seen;
  for (const CsvComments::SigmaLine& k : c.sigma_lines) {
    size_t nth = sigma_lines_seen[k.name]++;
    bool found = false;
    for (size_t m = 0; m < columns.markers.size() && !found; ++m) {
      if (columns.markers[m].name != k.name || kinds[m] != PointKind::kMarker) continue;
      if (nth == 0) {
        sigmas[m] = k.sigma_mm;
        found = true;
      } else {
        --nth;
      }
    }
    if (!found) {
      r.Warn(k.line, "'# capture_sigma_mm:' names " + Quote(k.name) +
                         ", which is not a marker column of the header (line " +
                         std::to_string(header_line) + ")");
    }
  }
  return sigmas;
}

// How the rows are read: the header's columns, and per marker the factor to the track's
// values (to mm for markers, 1 for the other kinds).
struct CsvLayout {
  const internal::CsvColumns& columns;
  size_t header_line;
  std::vector<double> factors;
  std::string units_name;

  std::string FieldName(size_t k) const {
    return "field " + std::to_string(k + 1) + " ('" + columns.names[k] + "')";
  }
};

// Samples with only some of x, y, z: read as gaps, and counted for one warning.
struct PartialSamples {
  size_t count = 0;
  size_t first_line = 0;
};

Status ReadFrameField(const CsvReader& r, const CsvLayout& L, std::string_view field_text,
                      size_t at, Rows* rows) {
  const std::string_view field = CsvField(field_text);
  const size_t column = *L.columns.frame;
  int64_t frame = 0;
  const auto fr = std::from_chars(field.data(), field.data() + field.size(), frame);
  if (fr.ec != std::errc() || fr.ptr != field.data() + field.size() || field.empty()) {
    return LineError(
        r.source, at,
        L.FieldName(column) + ": expected a whole frame number, found " + Quote(field));
  }
  if (rows->frames.empty() && !(std::abs(static_cast<double>(frame)) <= kMaxFrames)) {
    return LineError(r.source, at,
                     L.FieldName(column) + ": frame number " + std::string(field) +
                         " is out of range (up to 1e9 in magnitude)");
  }
  if (!rows->frames.empty() && frame != rows->frames.back() + 1) {
    return LineError(r.source, at,
                     L.FieldName(column) + ": expected frame " +
                         std::to_string(rows->frames.back() + 1) +
                         " (frames must be consecutive; write a gap as empty fields), found " +
                         std::to_string(frame));
  }
  rows->frames.push_back(frame);
  return Status::Ok();
}

// Marker k's fields of one row: x, y, z, then NAME[3] or the residual if the header has them.
Status ReadMarkerFields(const CsvReader& r, const CsvLayout& L,
                        const std::vector<std::string_view>& f, size_t at, size_t k, Rows* rows,
                        PartialSamples* partial) {
  const internal::CsvMarkerColumns& m = L.columns.markers[k];
  double xyz[3];
  int missing = 0;
  for (int a = 0; a < 3; ++a) {
    const std::string_view field = CsvField(f[m.xyz[a]]);
    xyz[a] = kNaN;
    if (field.empty() || IsNanText(field)) {
      ++missing;
      continue;
    }
    const std::optional<double> v = ParseFiniteDouble(field);
    if (!v) {
      return LineError(r.source, at,
                       L.FieldName(m.xyz[a]) + ": expected a number in " + L.units_name +
                           ", an empty field or NaN, found " + Quote(field));
    }
    xyz[a] = *v * L.factors[k];
    if (!std::isfinite(xyz[a])) {
      return LineError(r.source, at,
                       L.FieldName(m.xyz[a]) + ": " + std::string(field) + " " + L.units_name +
                           " is out of range in mm");
    }
    rows->steps[k].See(field, r.text.data());
  }
  if (missing > 0 && missing < 3) {
    if (partial->count++ == 0) partial->first_line = at;
    xyz[0] = xyz[1] = xyz[2] = kNaN;
  }
  rows->values.insert(rows->values.end(), xyz, xyz + 3);
  if (m.homogeneous) {
    const std::string_view field = CsvField(f[*m.homogeneous]);
    if (!field.empty() && !IsNanText(field) &&
        ParseFiniteDouble(field) != std::optional<double>(1.0)) {
      return LineError(r.source, at,
                       L.FieldName(*m.homogeneous) +
                           ": expected 1 (the homogeneous coordinate), an empty field or "
                           "NaN, found " +
                           Quote(field));
    }
  }
  if (m.residual) {
    const std::string_view field = CsvField(f[*m.residual]);
    double residual = kNaN;
    if (!field.empty() && !IsNanText(field)) {
      const std::optional<double> v = ParseFiniteDouble(field);
      if (!v) {
        return LineError(r.source, at,
                         L.FieldName(*m.residual) + ": expected a number, found " + Quote(field));
      }
      residual = *v;
    }
    rows->values.push_back(residual);
  }
  return Status::Ok();
}

// The rows after the header, each with the header's number of fields.
Status ReadCsvRows(CsvReader& r, const CsvLayout& L, size_t field_count, Rows* rows) {
  rows->steps.resize(L.columns.markers.size());
  // Room for every row left (reserved, not touched: the pages a row does not fill are
  // never faulted in), so that the rows are never moved as they grow. A row has the
  // header's fields, so at least as many bytes: the room is at most 8 bytes a byte.
  const size_t most = std::min(r.lines.RemainingLines(),
                               r.lines.RemainingBytes() / std::max<size_t>(1, field_count));
  size_t stride = 0;
  for (const internal::CsvMarkerColumns& m : L.columns.markers) stride += m.residual ? 4 : 3;
  if (L.columns.frame) rows->frames.reserve(most);
  rows->times.reserve(most);
  rows->lines.reserve(most);
  rows->values.reserve(most * stride);
  PartialSamples partial;
  std::string_view line;
  std::vector<std::string_view> f;
  while (r.lines.Next(&line)) {
    if (TrimSpaces(line).empty()) continue;
    internal::SplitTrimmedInto(line, ',', &f);
    const size_t at = r.lines.number();
    if (f.size() != field_count) {
      return LineError(r.source, at,
                       "expected " + std::to_string(field_count) +
                           " fields as in the header (line " + std::to_string(L.header_line) +
                           "), found " + std::to_string(f.size()));
    }
    if (L.columns.frame) {
      if (Status s = ReadFrameField(r, L, f[*L.columns.frame], at, rows); !s.ok()) return s;
    }
    const std::string_view time_text = CsvField(f[L.columns.time]);
    const std::optional<double> t = ParseFiniteDouble(time_text);
    if (!t) {
      return LineError(
          r.source, at,
          L.FieldName(L.columns.time) + ": expected a time in seconds, found " + Quote(time_text));
    }
    rows->times.push_back(*t);
    rows->lines.push_back(at);
    for (size_t k = 0; k < L.columns.markers.size(); ++k) {
      if (Status s = ReadMarkerFields(r, L, f, at, k, rows, &partial); !s.ok()) return s;
    }
  }
  if (partial.count > 0) {
    r.Warn(partial.first_line, std::to_string(partial.count) +
                                   " samples have only some of x, y, z; each is read as a gap");
  }
  return Status::Ok();
}

// The clock: a uniform grid through the time column.
Status CsvClock(CsvReader& r, const Rows& rows, std::optional<double> rate,
                const std::string& time_field, double tolerance, size_t header_line) {
  Take& take = r.out.take;
  const size_t n = rows.size();
  if (!rate) {
    Result<double> from_times = RateFromTimes(rows, r.source, header_line, time_field, tolerance);
    if (!from_times.ok()) return from_times.status();
    rate = *from_times;
  }
  take.frame_rate_hz = *rate;
  if (n == 0) return Status::Ok();
  const double origin = GridOrigin(rows.times, 1.0 / *rate, tolerance);
  const size_t bad = FirstRowOffGrid(rows.times, *rate, origin, tolerance);
  if (bad < n) {
    const double expected = origin + static_cast<double>(bad) / *rate;
    return LineError(r.source, rows.lines[bad],
                     time_field + ": expected " + Num(expected, 1e-9 / *rate) +
                         " s (a uniform step of " + Num(1.0 / *rate) + " s, " + Num(*rate) +
                         " Hz, from " + Num(origin, 1e-9 / *rate) + " s), found " +
                         Num(rows.times[bad]) + " (rows must be one frame apart)");
  }
  const double position = origin * *rate;
  if (!(std::abs(position) <= kMaxFrames + 2.0)) {  // + 2: room for Vicon's frame - 1
    return LineError(r.source, rows.lines[0],
                     time_field + ": " + Num(rows.times[0]) + " s is " + Num(position) +
                         " frames from 0 at " + Num(*rate) + " Hz; up to 1e9 are accepted");
  }
  take.first_frame = std::llround(position);
  const double offset_s = origin - static_cast<double>(take.first_frame) / *rate;
  if (std::abs(offset_s) * *rate > tolerance) {
    std::string text;
    AppendShortest(&text, offset_s);
    take.properties.emplace_back(kOffsetKey, text);
  }
  if (!rows.frames.empty())
    take.frame_number_base = static_cast<int>(rows.frames.front() - take.first_frame);
  return Status::Ok();
}

void AddCsvTracks(const CsvLayout& L, const std::vector<PointKind>& kinds,
                  const std::vector<double>& sigmas, const Rows& rows, Take* take) {
  const size_t n = rows.size();
  size_t stride = 0;
  for (const internal::CsvMarkerColumns& m : L.columns.markers) stride += m.residual ? 4 : 3;
  size_t offset = 0;
  for (size_t k = 0; k < L.columns.markers.size(); ++k) {
    const internal::CsvMarkerColumns& m = L.columns.markers[k];
    Track track;
    track.name = m.name;
    track.kind = kinds[k];
    track.quantum_mm = rows.steps[k].Mm(L.factors[k]);
    track.capture_sigma_mm = sigmas[k];
    track.positions_mm.resize(static_cast<Eigen::Index>(n), 3);
    if (m.residual) track.residuals.resize(static_cast<Eigen::Index>(n));
    for (size_t i = 0; i < n; ++i) {
      const double* v = &rows.values[i * stride + offset];
      track.positions_mm.row(static_cast<Eigen::Index>(i)) << v[0], v[1], v[2];
      if (m.residual) track.residuals[static_cast<Eigen::Index>(i)] = v[3];
    }
    offset += m.residual ? 4 : 3;
    take->tracks.push_back(std::move(track));
  }
}

}  // namespace

Result<TakeRead> ParseCsv(std::string_view text, const std::string& source,
                          const CsvReadOptions& options) {
  if (Status valid = options.Validate(); !valid.ok()) return valid;
  if (LooksLikeViconCsv(text)) return ParseViconCsv(text, source, options);
  CsvReader r{text, source, internal::TextLines(text), {}};
  CsvComments comments;
  std::string_view header;
  if (Status s = ReadCsvComments(r, &comments, &header); !s.ok()) return s;
  const size_t header_line = r.lines.number();
  const std::vector<std::string_view> header_fields = internal::SplitTrimmed(header, ',', false);
  Result<internal::CsvColumns> parsed =
      internal::ParseCsvColumns(header_fields, source, header_line);
  if (!parsed.ok()) return parsed.status();
  const internal::CsvColumns& columns = *parsed;

  const CsvUnits units = ChooseCsvUnits(r, options, columns.kinetics, header_line, &comments);
  const std::vector<PointKind> kinds = ColumnKinds(r, columns, comments, header_line);
  const std::vector<double> sigmas = ColumnSigmas(r, columns, kinds, comments, header_line);
  CsvLayout layout{columns, header_line, std::vector<double>(columns.markers.size()),
                   CsvUnitsName(units)};
  for (size_t m = 0; m < layout.factors.size(); ++m)
    layout.factors[m] = kinds[m] == PointKind::kMarker ? MmPerUnit(units) : 1.0;

  Rows rows;
  if (Status s = ReadCsvRows(r, layout, header_fields.size(), &rows); !s.ok()) return s;
  if (Status s = CsvClock(r, rows, comments.rate, layout.FieldName(columns.time),
                          options.time_tolerance_steps, header_line);
      !s.ok())
    return s;
  AddCsvTracks(layout, kinds, sigmas, rows, &r.out.take);
  return std::move(r.out);
}

Result<TakeRead> ParseCsv(std::string_view text, const std::string& source) {
  return ParseCsv(text, source, CsvReadOptions{});
}

Result<TakeRead> ReadCsv(const std::string& path, const CsvReadOptions& options) {
  Result<std::string> text = ReadFileToString(path);
  if (!text.ok()) return text.status();
  return ParseCsv(*text, path, options);
}

Result<TakeRead> ReadCsv(const std::string& path) { return ReadCsv(path, CsvReadOptions{}); }

std::string FormatCsv(const Take& take) {
  std::string out;
  auto one_line = [](std::string s) {
    for (char& c : s) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    return s;
  };
  out += "# ";
  out += kRateKey;
  out += ": ";
  AppendShortest(&out, take.frame_rate_hz);
  out += '\n';
  double offset_s = 0.0;
  for (const auto& [key, value] : take.properties) {
    if (key == kOffsetKey) {
      // Put back in the time column; ignored unless it is within a frame.
      const std::optional<double> d = ParseFiniteDouble(value);
      if (d && std::abs(*d) * take.frame_rate_hz <= 1.0) offset_s = *d;
      continue;
    }
    // The coordinates are written in mm, whatever unit the take was read from.
    out += "# " + one_line(key) + ": " + (key == kUnitsKey ? std::string("mm") : one_line(value)) +
           "\n";
  }
  for (const Track& t : take.tracks) {
    if (!t.IsMarker())
      out += std::string("# ") + kPointKindKey + ": " + PointKindName(t.kind) + " " +
             one_line(t.FileLabel()) + "\n";
  }
  for (const Track& t : take.tracks) {
    if (!t.IsMarker() || !(t.capture_sigma_mm > 0.0)) continue;
    out += std::string("# ") + kCaptureSigmaKey + ": ";
    AppendShortest(&out, t.capture_sigma_mm);
    out += " " + one_line(t.FileLabel()) + "\n";
  }
  out += "frame,time_s";
  for (const Track& t : take.tracks) {  // the file's labels (a repeated one as it was)
    const std::string& label = t.FileLabel();
    out += "," + label + "_x," + label + "_y," + label + "_z";
    if (t.residuals.size() != 0) out += "," + label + "_residual";
  }
  out += '\n';
  out.reserve(out.size() + static_cast<size_t>(take.FrameCount()) * (16 + 40 * take.tracks.size()));
  for (int64_t i = 0; i < take.FrameCount(); ++i) {
    out += std::to_string(take.first_frame + take.frame_number_base + i);
    out += ',';
    AppendShortest(&out, offset_s == 0.0 ? take.Time(i) : take.Time(i) + offset_s);
    for (const Track& t : take.tracks) {
      const bool valid = t.IsValid(i);
      for (int a = 0; a < 3; ++a) {
        out += ',';
        if (valid) AppendShortest(&out, t.positions_mm(i, a));
      }
      if (t.residuals.size() != 0) {
        out += ',';
        if (std::isfinite(t.residuals[i])) AppendShortest(&out, t.residuals[i]);
      }
    }
    out += '\n';
  }
  return out;
}

Status WriteCsv(const Take& take, const std::string& path) {
  const Status valid = take.Validate();
  if (!valid.ok()) return {valid.code(), path + ": cannot write: " + valid.message()};
  return WriteFileAtomically(path, FormatCsv(take));
}

}  // namespace mocap
