#include "mocap/io/trc.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>

#include "internal/number_text.h"
#include "internal/read_limits.h"
#include "internal/text_lines.h"
#include "internal/units.h"
#include "io/text_take_reader.h"
#include "mocap/io/atomic_file.h"

namespace mocap {

using internal::LineError;
namespace {

using internal::AppendShortest;
using internal::ParseFiniteDouble;
using internal::Readable;
using internal::TrimSpaces;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Frames of the grid without a row become gaps, within limits that keep a jumping Time
// column from sizing the take: at most kMaxFramesPerRow frames per row (plus
// kMaxFramesSlack), and at most kMaxGapSamples gap samples (empty frames x markers) beyond
// kMaxFramesPerRow times the samples the rows hold.
constexpr int64_t kMaxFramesPerRow = 16;
constexpr int64_t kMaxFramesSlack = 100000;
constexpr int64_t kMaxGapSamples = 10000000;
// Header fields kept as properties, in the order they are written.
const char kCaptureSigmaField[] = "MocapCaptureSigmaMm";
const char* const kKeptFields[] = {"CameraRate", "OrigDataRate", "OrigDataStartFrame",
                                   "OrigNumFrames"};

// A time for a message: six decimals as in the Time column of most files ("0.015000"),
// "%g" style where that would mislead or run long (1e+300).
std::string SecondsText(double t) {
  const double a = std::abs(t);
  return t == 0.0 || (a >= 1e-3 && a < 1e6) ? std::to_string(t) : Readable(t);
}

// A field for a message, cut after 40 bytes.
std::string Shortened(const std::string& field) {
  return field.size() > 40 ? field.substr(0, 40) + "..." : field;
}

using TrcReader = internal::TextTakeReader;

// Lines 1 to 3: PathFileType, then the DataRate ... keys and their values.
struct TrcHeader {
  char delimiter = '\t';
  std::vector<std::string_view> first;        // the fields of line 1
  std::map<std::string, std::string> fields;  // line 2's keys to line 3's values
  double data_rate = 0.0;
  std::string units;
  double to_mm = 1.0;
};

// Lines 4 and 5: the marker labels, then X1 Y1 Z1 ...
struct TrcLabels {
  std::vector<std::string> names;
  size_t line = 0;  // of the labels
};

// The data rows as read, before they are laid on the frame grid.
struct TrcRows {
  std::vector<double> times;
  std::vector<double> coords;  // per row, per marker: x, y, z (mm)
  std::vector<size_t> lines;
  std::vector<internal::DigitStep> steps;  // each marker's printed step
  size_t size() const { return times.size(); }
};

constexpr int64_t kSkipped = std::numeric_limits<int64_t>::min();

// Where the rows go on the frame grid.
struct TrcGrid {
  std::vector<int64_t> frame_of;  // per row: its frame, or kSkipped
  int64_t first_frame = 0;
  int64_t frames = 0;
};

Status ReadTrcHeader(TrcReader& r, TrcHeader* h) {
  std::string_view line;
  if (!r.lines.Next(&line) || line.substr(0, 12) != "PathFileType") {
    return LineError(r.source, r.lines.number(),
                     "expected a TRC file starting with 'PathFileType'");
  }
  h->delimiter = line.find('\t') != std::string_view::npos ? '\t' : ',';
  h->first = internal::SplitTrimmed(line, h->delimiter);
  std::string_view keys_line, values_line;
  if (!r.lines.Next(&keys_line) || !r.lines.Next(&values_line)) {
    return LineError(r.source, r.lines.number(),
                     "expected the DataRate ... header and its values on lines 2 and 3");
  }
  const std::vector<std::string_view> keys = internal::SplitTrimmed(keys_line, h->delimiter);
  const std::vector<std::string_view> values = internal::SplitTrimmed(values_line, h->delimiter);
  std::map<std::string, std::string>& header = h->fields;
  for (size_t i = 0; i < keys.size(); ++i) {
    if (!keys[i].empty())
      header[std::string(keys[i])] = i < values.size() ? std::string(values[i]) : "";
  }
  const std::optional<double> data_rate = ParseFiniteDouble(header["DataRate"]);
  if (!data_rate || !internal::IsSaneFrameRate(*data_rate)) {
    return LineError(r.source, 3,
                     "expected a DataRate of " + internal::SaneFrameRateRange() + ", found '" +
                         (data_rate ? Readable(*data_rate) : Shortened(header["DataRate"])) + "'");
  }
  h->data_rate = *data_rate;
  bool known_unit = true;
  h->units = header.count("Units") ? header["Units"] : "mm";
  h->to_mm = internal::LengthUnitToMm(h->units, &known_unit);
  if (!known_unit) r.Warn(3, "unknown Units '" + h->units + "'; taking the coordinates as mm");
  return Status::Ok();
}

Status ReadTrcLabels(TrcReader& r, char delimiter, TrcLabels* labels) {
  std::string_view labels_line, axes_line;
  if (!r.lines.Next(&labels_line) || !r.lines.Next(&axes_line)) {
    return LineError(r.source, r.lines.number(),
                     "expected the Frame# Time labels line and the X1 Y1 Z1 line");
  }
  labels->line = r.lines.number() - 1;
  const std::vector<std::string_view> label_fields =
      internal::SplitTrimmed(labels_line, delimiter, false);
  if (label_fields.size() < 2 || TrimSpaces(label_fields[0]) != "Frame#") {
    return LineError(r.source, labels->line, "expected 'Frame#' to start the labels line");
  }
  // The labels are the non-empty fields after Time, in order (writers space them two or
  // three fields apart); each names the next three data columns.
  size_t trimmed = 0;
  for (size_t i = 2; i < label_fields.size(); ++i) {
    const std::string t(TrimSpaces(label_fields[i]));
    if (t.empty()) continue;
    if (t != label_fields[i]) ++trimmed;
    labels->names.push_back(t);
  }
  if (trimmed > 0)
    r.Warn(labels->line, std::to_string(trimmed) + " labels had surrounding spaces; trimmed");
  return Status::Ok();
}

Status ReadTrcRows(TrcReader& r, const TrcHeader& h, const TrcLabels& labels, TrcRows* rows) {
  const size_t markers = labels.names.size();
  rows->steps.resize(markers);
  size_t short_rows = 0, long_rows = 0, first_long = 0;
  // Room for every line left (reserved, not touched), so that the rows are never moved;
  // not where short rows could ask for more than a coordinate a byte (then they grow).
  const size_t most = r.lines.RemainingLines();
  if (most * 3 * std::max<size_t>(1, markers) <= r.lines.RemainingBytes()) {
    rows->times.reserve(most);
    rows->lines.reserve(most);
    rows->coords.reserve(most * 3 * markers);
  }
  std::string_view line;
  std::vector<std::string_view> f;
  while (r.lines.Next(&line)) {
    internal::SplitTrimmedInto(line, h.delimiter, &f);
    if (std::all_of(f.begin(), f.end(), [](std::string_view x) { return x.empty(); })) continue;
    if (f.size() < 2)
      return LineError(r.source, r.lines.number(), "expected a frame number and a time");
    const std::optional<double> t = ParseFiniteDouble(f[1]);
    if (!t)
      return LineError(
          r.source, r.lines.number(),
          "field 2 (Time): expected a time in seconds, found '" + std::string(f[1]) + "'");
    if (f.size() < 2 + 3 * markers) ++short_rows;
    if (std::any_of(f.begin() + static_cast<long>(std::min(f.size(), 2 + 3 * markers)), f.end(),
                    [](std::string_view x) { return !x.empty(); })) {
      if (long_rows++ == 0) first_long = r.lines.number();
    }
    rows->times.push_back(*t);
    rows->lines.push_back(r.lines.number());
    for (size_t m = 0; m < markers; ++m) {
      double xyz[3];
      if (const std::optional<std::string> e = internal::ParseMarkerFields(
              f, 2 + 3 * m, h.to_mm, labels.names[m], xyz, &rows->steps[m], r.text.data())) {
        return LineError(r.source, r.lines.number(), *e);
      }
      rows->coords.insert(rows->coords.end(), xyz, xyz + 3);
    }
  }
  if (short_rows > 0)
    r.Warn(labels.line, std::to_string(short_rows) +
                            " rows are shorter than the labels; the missing fields are gaps");
  if (long_rows > 0) {
    r.Warn(first_long, std::to_string(long_rows) + " rows have unlabelled columns beyond the " +
                           std::to_string(markers) +
                           " labelled markers; those columns are dropped");
  }
  return Status::Ok();
}

// NumMarkers and NumFrames against the labels and rows, which are followed.
void WarnOfHeaderCounts(TrcReader& r, TrcHeader& h, size_t markers, size_t rows) {
  std::map<std::string, std::string>& header = h.fields;
  if (const std::optional<double> n = ParseFiniteDouble(header["NumMarkers"]);
      n && *n != static_cast<double>(markers)) {
    r.Warn(3, "NumMarkers says " + header["NumMarkers"] + " but " + std::to_string(markers) +
                  " markers are labelled; following the labels");
  }
  if (const std::optional<double> n = ParseFiniteDouble(header["NumFrames"]);
      n && *n != static_cast<double>(rows)) {
    r.Warn(3, "NumFrames says " + header["NumFrames"] + " but the file holds " +
                  std::to_string(rows) + " rows; following the rows");
  }
}

// The rate: DataRate, unless the time column steps at another rate (more than the 5 % that
// times printed to a few decimals can account for).
Result<double> TrcRate(TrcReader& r, double data_rate, const TrcRows& rows) {
  double rate = data_rate;
  const std::vector<double>& times = rows.times;
  if (rows.size() >= 2) {
    std::vector<double> steps(rows.size() - 1);
    for (size_t i = 0; i + 1 < rows.size(); ++i) steps[i] = times[i + 1] - times[i];
    const size_t middle = (steps.size() - 1) / 2;
    std::nth_element(steps.begin(), steps.begin() + static_cast<long>(middle), steps.end());
    const double step = steps[middle];
    if (!(step > 0.0)) {
      return LineError(r.source, rows.lines[1],
                       "field 2 (Time): times must increase from row to row");
    }
    if (std::abs(step * rate - 1.0) > 0.05) {
      double from_times = 1.0 / step;
      if (std::abs(from_times - std::round(from_times)) < 1e-3 * from_times)
        from_times = std::round(from_times);
      if (!internal::IsSaneFrameRate(from_times)) {
        return LineError(r.source, rows.lines[1],
                         "field 2 (Time): the Time column steps " + Readable(step) + " s (" +
                             Readable(from_times) + " Hz); expected a frame rate of " +
                             internal::SaneFrameRateRange());
      }
      r.Warn(rows.lines[1], "the Time column steps " + SecondsText(step) + " s (" +
                                Readable(from_times) + " Hz) but DataRate says " +
                                Readable(data_rate) + "; following the Time column");
      rate = from_times;
    }
  }
  return rate;
}

// Each row goes to the frame of the grid nearest its time; a row between frames is
// skipped, a frame without a row is a gap.
Status PlaceRowsOnGrid(TrcReader& r, const TrcRows& rows, double rate, size_t markers,
                       size_t labels_line, TrcGrid* grid) {
  const std::vector<double>& times = rows.times;
  const std::vector<size_t>& row_lines = rows.lines;
  const size_t n = rows.size();
  grid->frame_of.assign(n, kSkipped);
  size_t off_grid = 0, first_off_grid = 0;
  int64_t previous = kSkipped;
  for (size_t i = 0; i < n; ++i) {
    const double position = times[i] * rate;
    if (!(std::abs(position) < 1e12)) {
      return LineError(r.source, row_lines[i],
                       "field 2 (Time): " + SecondsText(times[i]) + " s is out of range");
    }
    const int64_t k = std::llround(position);
    if (i > 0 && !(times[i] > times[i - 1])) {
      return LineError(r.source, row_lines[i],
                       "field 2 (Time): " + SecondsText(times[i]) +
                           " s does not come after the previous row's " +
                           SecondsText(times[i - 1]) + " s");
    }
    // Off the grid, or on a frame an earlier row already holds.
    if (std::abs(position - static_cast<double>(k)) > 0.25 || k <= previous) {
      if (off_grid++ == 0) first_off_grid = row_lines[i];
      continue;
    }
    grid->frame_of[i] = previous = k;
  }
  if (off_grid > 0) {
    r.Warn(first_off_grid,
           std::to_string(off_grid) + " rows have times between the frames of the " +
               Readable(rate) +
               " Hz grid (or on a frame an earlier row holds); those rows are skipped");
  }
  int64_t last_frame = -1;
  bool any = false;
  for (size_t i = 0; i < n; ++i) {
    if (grid->frame_of[i] == kSkipped) continue;
    if (!any) grid->first_frame = grid->frame_of[i];
    any = true;
    last_frame = grid->frame_of[i];
  }
  const int64_t frames = grid->frames = last_frame - grid->first_frame + 1;
  // Frames without rows become gaps, but a time column that jumps far ahead is an error.
  const int64_t held = static_cast<int64_t>(n - off_grid);
  const int64_t empty = frames - held;
  const int64_t width = std::max<int64_t>(1, static_cast<int64_t>(markers));
  if (frames > kMaxFramesPerRow * static_cast<int64_t>(n) + kMaxFramesSlack ||
      empty > (kMaxFramesPerRow * held * width + kMaxGapSamples) / width) {
    return LineError(r.source, row_lines.back(),
                     "field 2 (Time): the " + std::to_string(n) + " rows span " +
                         std::to_string(frames) + " frames of the " + Readable(rate) +
                         " Hz grid; the Time column jumps");
  }
  if (empty > 0) {
    r.Warn(labels_line, std::to_string(empty) + " frames of the grid have no row; they are gaps");
  }
  return Status::Ok();
}

void AddTrcTracks(const TrcLabels& labels, const TrcRows& rows, const TrcGrid& grid, double to_mm,
                  Take* take) {
  const size_t markers = labels.names.size();
  for (size_t m = 0; m < markers; ++m) {
    Track t;
    t.name = labels.names[m];
    t.quantum_mm = rows.steps[m].Mm(to_mm);
    t.positions_mm.setConstant(grid.frames, 3, kNaN);
    for (size_t i = 0; i < rows.size(); ++i) {
      if (grid.frame_of[i] == kSkipped) continue;
      const double* v = &rows.coords[(i * markers + m) * 3];
      t.positions_mm.row(grid.frame_of[i] - grid.first_frame) << v[0], v[1], v[2];
    }
    take->tracks.push_back(std::move(t));
  }
}

// MocapCaptureSigmaMm (written by a cleanup, see FormatTrc): one sigma per marker.
void ReadTrcCaptureSigmas(TrcReader& r, TrcHeader& h) {
  std::map<std::string, std::string>& header = h.fields;
  if (!header.count(kCaptureSigmaField)) return;
  Take& take = r.out.take;
  std::vector<double> sigmas;
  bool ok = true;
  for (std::string_view v : internal::SplitTrimmed(header[kCaptureSigmaField], ' ')) {
    if (v.empty()) continue;
    const std::optional<double> s = ParseFiniteDouble(v);
    ok = ok && s && *s >= 0.0 && *s <= kMaxCaptureSigmaMm;
    sigmas.push_back(s.value_or(0.0));
  }
  if (ok && sigmas.size() == take.tracks.size()) {
    for (size_t m = 0; m < sigmas.size(); ++m) take.tracks[m].capture_sigma_mm = sigmas[m];
  } else {
    r.Warn(3, std::string(kCaptureSigmaField) + " should hold one sigma from 0 to " +
                  Readable(kMaxCaptureSigmaMm) + " mm per marker (" +
                  std::to_string(take.tracks.size()) + "), found '" +
                  Shortened(header[kCaptureSigmaField]) + "'; ignored");
  }
}

// The units, line 1's file name and the header fields written back (kKeptFields).
void KeepTrcHeaderFields(TrcHeader& h, Take* take) {
  take->properties.emplace_back("units", h.units);
  if (h.first.size() > 3)
    take->properties.emplace_back("trc.PathFileName", std::string(h.first[3]));
  for (const char* key : kKeptFields) {
    if (h.fields.count(key))
      take->properties.emplace_back(std::string("trc.") + key, h.fields[key]);
  }
}

}  // namespace

Result<TakeRead> ParseTrc(std::string_view text, const std::string& source) {
  TrcReader r{text, source, internal::TextLines(text), {}};
  TrcHeader header;
  if (Status s = ReadTrcHeader(r, &header); !s.ok()) return s;
  TrcLabels labels;
  if (Status s = ReadTrcLabels(r, header.delimiter, &labels); !s.ok()) return s;
  TrcRows rows;
  if (Status s = ReadTrcRows(r, header, labels, &rows); !s.ok()) return s;
  WarnOfHeaderCounts(r, header, labels.names.size(), rows.size());
  const Result<double> rate = TrcRate(r, header.data_rate, rows);
  if (!rate.ok()) return rate.status();

  Take& take = r.out.take;
  take.source_format = "TRC";
  take.frame_rate_hz = *rate;
  take.frame_number_base = 1;
  TrcGrid grid;
  if (Status s = PlaceRowsOnGrid(r, rows, *rate, labels.names.size(), labels.line, &grid); !s.ok())
    return s;
  take.first_frame = grid.first_frame;
  AddTrcTracks(labels, rows, grid, header.to_mm, &take);
  ReadTrcCaptureSigmas(r, header);
  KeepTrcHeaderFields(header, &take);
  return std::move(r.out);
}

Result<TakeRead> ReadTrc(const std::string& path) {
  Result<std::string> text = ReadFileToString(path);
  if (!text.ok()) return text.status();
  return ParseTrc(*text, path);
}

std::string FormatTrc(const Take& take, const std::string& file_name) {
  bool known = true;
  std::string units = take.Property("units");
  if (units.empty()) units = "mm";
  const double to_mm = internal::LengthUnitToMm(units, &known);
  if (!known) units = "mm";
  auto property_or = [&](const char* key, const std::string& fallback) {
    const std::string v = take.Property(std::string("trc.") + key);
    return v.empty() ? fallback : v;
  };
  std::string rate;
  AppendShortest(&rate, take.frame_rate_hz);
  const int64_t frames = take.FrameCount();
  std::string out = "PathFileType\t4\t(X/Y/Z)\t" + file_name + "\n";
  // A cleanup's output records the capture's noise per marker (Track::capture_sigma_mm) in
  // one more header field, after the eight standard ones; a capture gets none.
  std::string sigmas;
  bool any_sigma = false;
  for (const Track& t : take.tracks) {
    if (!sigmas.empty()) sigmas += ' ';
    AppendShortest(&sigmas, t.capture_sigma_mm);
    any_sigma |= t.capture_sigma_mm > 0.0;
  }
  out +=
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNu"
      "mFrames";
  out += any_sigma ? std::string("\t") + kCaptureSigmaField + "\n" : "\n";
  out += rate + "\t" + property_or("CameraRate", rate) + "\t" + std::to_string(frames) + "\t" +
         std::to_string(take.tracks.size()) + "\t" + units + "\t" +
         property_or("OrigDataRate", rate) + "\t" +
         property_or("OrigDataStartFrame", std::to_string(take.first_frame + 1)) + "\t" +
         property_or("OrigNumFrames", std::to_string(frames));
  out += any_sigma ? "\t" + sigmas + "\n" : "\n";
  out += "Frame#\tTime";
  for (const Track& t : take.tracks) out += "\t" + t.FileLabel() + "\t\t";
  out += "\n\t";
  for (size_t m = 1; m <= take.tracks.size(); ++m) {
    const std::string k = std::to_string(m);
    out += "\tX" + k + "\tY" + k + "\tZ" + k;
  }
  out += "\n\n";
  for (int64_t i = 0; i < frames; ++i) {
    out += std::to_string(take.first_frame + i + 1);
    out += '\t';
    AppendShortest(&out, take.Time(i));
    for (const Track& t : take.tracks) {
      const bool valid = t.IsValid(i);
      const double unit = t.IsMarker() ? to_mm : 1.0;  // other kinds are not lengths
      for (int a = 0; a < 3; ++a) {
        out += '\t';
        if (valid) AppendShortest(&out, t.positions_mm(i, a) / unit);
      }
    }
    out += '\n';
  }
  return out;
}

Status WriteTrc(const Take& take, const std::string& path) {
  const Status valid = take.Validate();
  if (!valid.ok()) return {valid.code(), path + ": cannot write: " + valid.message()};
  // Take::Validate holds the rate to take/limits.h's range, as every reader does.
  return WriteFileAtomically(path,
                             FormatTrc(take, std::filesystem::path(path).filename().string()));
}

}  // namespace mocap
