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
constexpr double kMinRateHz = 1e-3;
constexpr double kMaxRateHz = 1e6;
constexpr double kMaxFrames = 1e9;  // |first frame number| and |first time / step|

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

Result<TakeRead> ParseCsv(std::string_view text, const std::string& source,
                          const CsvReadOptions& options) {
  if (Status valid = options.Validate(); !valid.ok()) return valid;
  if (LooksLikeViconCsv(text)) return ParseViconCsv(text, source, options);
  TakeRead out;
  Take& take = out.take;
  internal::TextLines lines(text);
  std::string_view line;

  // Comments before the header.
  std::optional<double> rate;
  std::optional<CsvUnits> file_units;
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
  bool have_header = false;
  while (lines.Next(&line)) {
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
    if (key == kRateKey) {
      const std::optional<double> r = ParseFiniteDouble(value);
      if (!r || *r <= 0.0) {
        return LineError(
            source, lines.number(),
            "expected a positive frame rate after '# frame_rate_hz:', found " + Quote(value));
      }
      if (!(*r >= kMinRateHz && *r <= kMaxRateHz)) {
        return LineError(
            source, lines.number(),
            "expected a frame rate from 0.001 Hz to 1e6 Hz after '# frame_rate_hz:', found " +
                Quote(value));
      }
      rate = *r;
    } else if (key == kUnitsKey) {
      file_units = ParseCsvUnits(value);
      if (!file_units) {
        return LineError(source, lines.number(),
                         "expected mm, cm or m after '# units:', found " + Quote(value));
      }
      units_property = take.properties.size();
      take.properties.emplace_back(key, CsvUnitsName(*file_units));
    } else if (key == kPointKindKey) {
      const size_t space = value.find(' ');
      const std::optional<PointKind> kind = ParsePointKind(value.substr(0, space));
      const std::string name(space == std::string::npos
                                 ? std::string_view()
                                 : TrimSpaces(std::string_view(value).substr(space)));
      if (!kind || *kind == PointKind::kMarker || name.empty()) {
        return LineError(
            source, lines.number(),
            "expected a kind (angle, force, moment, power, scalar, reaction or other) and "
            "a column name after '# point_kind:', as in '# point_kind: moment LHipMoment', "
            "found " +
                Quote(value));
      }
      kind_lines.push_back({*kind, name, lines.number()});
    } else if (key == kCaptureSigmaKey) {
      // Written by a cleanup; a line that does not parse is ignored with a warning (the
      // coordinates are fine without it).
      const size_t space = value.find(' ');
      const std::optional<double> sigma =
          ParseFiniteDouble(std::string_view(value).substr(0, space));
      const std::string name(space == std::string::npos
                                 ? std::string_view()
                                 : TrimSpaces(std::string_view(value).substr(space)));
      if (!sigma || *sigma < 0.0 || *sigma > kMaxCaptureSigmaMm || name.empty()) {
        out.warnings.push_back(source + ":" + std::to_string(lines.number()) +
                               ": expected a noise sigma in mm (0 to 1000) and a marker name after "
                               "'# capture_sigma_mm:', as in "
                               "'# capture_sigma_mm: 0.15 LASI', found " +
                               Quote(value) + "; ignored");
      } else {
        sigma_lines.push_back({*sigma, name, lines.number()});
      }
    } else if (key != kOffsetKey) {  // the offset is the time column's, found again below
      take.properties.emplace_back(key, value);
    }
  }
  if (!have_header) {
    return LineError(source, lines.number(),
                     "expected a header row 'frame,time_s,...', found none");
  }
  const size_t header_line = lines.number();
  const std::vector<std::string_view> header_fields = internal::SplitTrimmed(line, ',', false);
  Result<internal::CsvColumns> parsed =
      internal::ParseCsvColumns(header_fields, source, header_line);
  if (!parsed.ok()) return parsed.status();
  const internal::CsvColumns& columns = *parsed;
  const size_t field_count = header_fields.size();
  auto field_name = [&](size_t k) {
    return "field " + std::to_string(k + 1) + " ('" + columns.names[k] + "')";
  };

  // The units: the caller's, else the file's, else metres for Kinetics Toolkit, else mm.
  if (columns.kinetics && !file_units) file_units = CsvUnits::kMetres;
  const CsvUnits units = options.units.value_or(file_units.value_or(CsvUnits::kMillimetres));
  if (options.units && file_units && *options.units != *file_units) {
    out.warnings.push_back(source + ":" + std::to_string(header_line) +
                           ": the file's coordinates are in " + CsvUnitsName(*file_units) +
                           " but were read as " + CsvUnitsName(units) + " as asked");
  }
  if (units_property) {
    take.properties[*units_property].second = CsvUnitsName(units);
  } else if (options.units || file_units) {
    take.properties.emplace_back(kUnitsKey, CsvUnitsName(units));
  }
  const double to_mm = MmPerUnit(units);
  const std::string units_name = CsvUnitsName(units);
  // Columns that point_kind lines name are not markers: their numbers are kept as they are
  // (degrees, N, Nmm, W), whatever the units.
  std::vector<PointKind> kinds(columns.markers.size(), PointKind::kMarker);
  for (const KindLine& k : kind_lines) {
    bool found = false;
    for (size_t m = 0; m < columns.markers.size(); ++m) {
      if (columns.markers[m].name == k.name) kinds[m] = k.kind, found = true;
    }
    if (!found) {
      out.warnings.push_back(source + ":" + std::to_string(k.line) + ": '# point_kind:' names " +
                             Quote(k.name) + ", which no column of the header (line " +
                             std::to_string(header_line) + ") has");
    }
  }
  // The n-th line naming a marker is the n-th marker column of that name (the writer puts
  // one line per marker, in column order).
  std::vector<double> sigmas(columns.markers.size(), 0.0);
  std::map<std::string, size_t> sigma_lines_seen;
  for (const SigmaLine& k : sigma_lines) {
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
      out.warnings.push_back(source + ":" + std::to_string(k.line) +
                             ": '# capture_sigma_mm:' names " + Quote(k.name) +
                             ", which is not a marker column of the header (line " +
                             std::to_string(header_line) + ")");
    }
  }
  std::vector<double> factors(columns.markers.size());
  for (size_t m = 0; m < factors.size(); ++m)
    factors[m] = kinds[m] == PointKind::kMarker ? to_mm : 1.0;

  // The rows.
  Rows rows;
  std::vector<internal::DigitStep> steps(columns.markers.size());  // each marker's printed step
  size_t partial_samples = 0, first_partial_line = 0;
  while (lines.Next(&line)) {
    if (TrimSpaces(line).empty()) continue;
    const std::vector<std::string_view> f = internal::SplitTrimmed(line, ',');
    const size_t at = lines.number();
    if (f.size() != field_count) {
      return LineError(source, at,
                       "expected " + std::to_string(field_count) +
                           " fields as in the header (line " + std::to_string(header_line) +
                           "), found " + std::to_string(f.size()));
    }
    if (columns.frame) {
      const std::string_view field = CsvField(f[*columns.frame]);
      int64_t frame = 0;
      const auto fr = std::from_chars(field.data(), field.data() + field.size(), frame);
      if (fr.ec != std::errc() || fr.ptr != field.data() + field.size() || field.empty()) {
        return LineError(
            source, at,
            field_name(*columns.frame) + ": expected a whole frame number, found " + Quote(field));
      }
      if (rows.frames.empty() && !(std::abs(static_cast<double>(frame)) <= kMaxFrames)) {
        return LineError(source, at,
                         field_name(*columns.frame) + ": frame number " + std::string(field) +
                             " is out of range (up to 1e9 in magnitude)");
      }
      if (!rows.frames.empty() && frame != rows.frames.back() + 1) {
        return LineError(source, at,
                         field_name(*columns.frame) + ": expected frame " +
                             std::to_string(rows.frames.back() + 1) +
                             " (frames must be consecutive; write a gap as empty fields), found " +
                             std::to_string(frame));
      }
      rows.frames.push_back(frame);
    }
    const std::string_view time_text = CsvField(f[columns.time]);
    const std::optional<double> t = ParseFiniteDouble(time_text);
    if (!t) {
      return LineError(
          source, at,
          field_name(columns.time) + ": expected a time in seconds, found " + Quote(time_text));
    }
    rows.times.push_back(*t);
    rows.lines.push_back(at);
    for (size_t k = 0; k < columns.markers.size(); ++k) {
      const internal::CsvMarkerColumns& m = columns.markers[k];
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
          return LineError(source, at,
                           field_name(m.xyz[a]) + ": expected a number in " + units_name +
                               ", an empty field or NaN, found " + Quote(field));
        }
        xyz[a] = *v * factors[k];
        if (!std::isfinite(xyz[a])) {
          return LineError(source, at,
                           field_name(m.xyz[a]) + ": " + std::string(field) + " " + units_name +
                               " is out of range in mm");
        }
        steps[k].See(field, text.data());
      }
      if (missing > 0 && missing < 3) {
        if (partial_samples++ == 0) first_partial_line = at;
        xyz[0] = xyz[1] = xyz[2] = kNaN;
      }
      rows.values.insert(rows.values.end(), xyz, xyz + 3);
      if (m.homogeneous) {
        const std::string_view field = CsvField(f[*m.homogeneous]);
        if (!field.empty() && !IsNanText(field) &&
            ParseFiniteDouble(field) != std::optional<double>(1.0)) {
          return LineError(source, at,
                           field_name(*m.homogeneous) +
                               ": expected 1 (the homogeneous coordinate), an empty field or "
                               "NaN, found " +
                               Quote(field));
        }
      }
      if (m.residual) {
        const std::string_view field = CsvField(f[*m.residual]);
        double r = kNaN;
        if (!field.empty() && !IsNanText(field)) {
          const std::optional<double> v = ParseFiniteDouble(field);
          if (!v)
            return LineError(
                source, at, field_name(*m.residual) + ": expected a number, found " + Quote(field));
          r = *v;
        }
        rows.values.push_back(r);
      }
    }
  }
  if (partial_samples > 0) {
    out.warnings.push_back(source + ":" + std::to_string(first_partial_line) + ": " +
                           std::to_string(partial_samples) +
                           " samples have only some of x, y, z; each is read as a gap");
  }

  // The clock: a uniform grid through the time column.
  const size_t n = rows.size();
  const std::string time_field = field_name(columns.time);
  const double tolerance = options.time_tolerance_steps;
  if (!rate) {
    Result<double> r = RateFromTimes(rows, source, header_line, time_field, tolerance);
    if (!r.ok()) return r.status();
    rate = *r;
  }
  take.frame_rate_hz = *rate;
  if (n > 0) {
    const double origin = GridOrigin(rows.times, 1.0 / *rate, tolerance);
    const size_t bad = FirstRowOffGrid(rows.times, *rate, origin, tolerance);
    if (bad < n) {
      const double expected = origin + static_cast<double>(bad) / *rate;
      return LineError(source, rows.lines[bad],
                       time_field + ": expected " + Num(expected, 1e-9 / *rate) +
                           " s (a uniform step of " + Num(1.0 / *rate) + " s, " + Num(*rate) +
                           " Hz, from " + Num(origin, 1e-9 / *rate) + " s), found " +
                           Num(rows.times[bad]) + " (rows must be one frame apart)");
    }
    const double position = origin * *rate;
    if (!(std::abs(position) <= kMaxFrames + 2.0)) {  // + 2: room for Vicon's frame - 1
      return LineError(source, rows.lines[0],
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
  }

  size_t stride = 0;
  for (const internal::CsvMarkerColumns& m : columns.markers) stride += m.residual ? 4 : 3;
  size_t offset = 0;
  for (size_t k = 0; k < columns.markers.size(); ++k) {
    const internal::CsvMarkerColumns& m = columns.markers[k];
    Track track;
    track.name = m.name;
    track.kind = kinds[k];
    track.quantum_mm = steps[k].Mm(factors[k]);
    track.capture_sigma_mm = sigmas[k];
    track.positions_mm.resize(static_cast<Eigen::Index>(n), 3);
    if (m.residual) track.residuals.resize(static_cast<Eigen::Index>(n));
    for (size_t i = 0; i < n; ++i) {
      const double* v = &rows.values[i * stride + offset];
      track.positions_mm.row(static_cast<Eigen::Index>(i)) << v[0], v[1], v[2];
      if (m.residual) track.residuals[static_cast<Eigen::Index>(i)] = v[3];
    }
    offset += m.residual ? 4 : 3;
    take.tracks.push_back(std::move(track));
  }
  return out;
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
             one_line(t.name) + "\n";
  }
  for (const Track& t : take.tracks) {
    if (!t.IsMarker() || !(t.capture_sigma_mm > 0.0)) continue;
    out += std::string("# ") + kCaptureSigmaKey + ": ";
    AppendShortest(&out, t.capture_sigma_mm);
    out += " " + one_line(t.name) + "\n";
  }
  out += "frame,time_s";
  for (const Track& t : take.tracks) {
    out += "," + t.name + "_x," + t.name + "_y," + t.name + "_z";
    if (t.residuals.size() != 0) out += "," + t.name + "_residual";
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
