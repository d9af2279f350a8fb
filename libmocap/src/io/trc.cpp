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

}  // namespace

Result<TakeRead> ParseTrc(std::string_view text, const std::string& source) {
  TakeRead out;
  auto warn = [&](size_t line, const std::string& w) {
    out.warnings.push_back(source + ":" + std::to_string(line) + ": " + w);
  };
  internal::TextLines lines(text);
  std::string_view line;
  if (!lines.Next(&line) || line.substr(0, 12) != "PathFileType") {
    return LineError(source, lines.number(), "expected a TRC file starting with 'PathFileType'");
  }
  const char delimiter = line.find('\t') != std::string_view::npos ? '\t' : ',';
  const std::vector<std::string_view> first = internal::SplitTrimmed(line, delimiter);
  std::string_view keys_line, values_line;
  if (!lines.Next(&keys_line) || !lines.Next(&values_line)) {
    return LineError(source, lines.number(),
                     "expected the DataRate ... header and its values on lines 2 and 3");
  }
  const std::vector<std::string_view> keys = internal::SplitTrimmed(keys_line, delimiter);
  const std::vector<std::string_view> values = internal::SplitTrimmed(values_line, delimiter);
  std::map<std::string, std::string> header;
  for (size_t i = 0; i < keys.size(); ++i) {
    if (!keys[i].empty())
      header[std::string(keys[i])] = i < values.size() ? std::string(values[i]) : "";
  }
  const std::optional<double> data_rate = ParseFiniteDouble(header["DataRate"]);
  if (!data_rate || !internal::IsSaneFrameRate(*data_rate)) {
    return LineError(source, 3,
                     "expected a positive DataRate of at most " + Readable(kMaxFrameRateHz) +
                         " Hz, found '" +
                         (data_rate ? Readable(*data_rate) : Shortened(header["DataRate"])) + "'");
  }
  bool known_unit = true;
  const std::string units = header.count("Units") ? header["Units"] : "mm";
  const double to_mm = internal::LengthUnitToMm(units, &known_unit);
  if (!known_unit) warn(3, "unknown Units '" + units + "'; taking the coordinates as mm");

  std::string_view labels_line, axes_line;
  if (!lines.Next(&labels_line) || !lines.Next(&axes_line)) {
    return LineError(source, lines.number(),
                     "expected the Frame# Time labels line and the X1 Y1 Z1 line");
  }
  const size_t labels_at = lines.number() - 1;
  const std::vector<std::string_view> label_fields =
      internal::SplitTrimmed(labels_line, delimiter, false);
  if (label_fields.size() < 2 || TrimSpaces(label_fields[0]) != "Frame#") {
    return LineError(source, labels_at, "expected 'Frame#' to start the labels line");
  }
  // The labels are the non-empty fields after Time, in order (writers space them two or
  // three fields apart); each names the next three data columns.
  std::vector<std::string> labels;
  size_t trimmed = 0;
  for (size_t i = 2; i < label_fields.size(); ++i) {
    const std::string t(TrimSpaces(label_fields[i]));
    if (t.empty()) continue;
    if (t != label_fields[i]) ++trimmed;
    labels.push_back(t);
  }
  if (trimmed > 0)
    warn(labels_at, std::to_string(trimmed) + " labels had surrounding spaces; trimmed");

  // Rows.
  const size_t markers = labels.size();
  std::vector<double> times, coords;
  std::vector<size_t> row_lines;
  std::vector<internal::DigitStep> steps(markers);  // each marker's printed step
  size_t short_rows = 0, long_rows = 0, first_long = 0;
  while (lines.Next(&line)) {
    const std::vector<std::string_view> f = internal::SplitTrimmed(line, delimiter);
    if (std::all_of(f.begin(), f.end(), [](std::string_view x) { return x.empty(); })) continue;
    if (f.size() < 2)
      return LineError(source, lines.number(), "expected a frame number and a time");
    const std::optional<double> t = ParseFiniteDouble(f[1]);
    if (!t)
      return LineError(
          source, lines.number(),
          "field 2 (Time): expected a time in seconds, found '" + std::string(f[1]) + "'");
    if (f.size() < 2 + 3 * markers) ++short_rows;
    if (std::any_of(f.begin() + static_cast<long>(std::min(f.size(), 2 + 3 * markers)), f.end(),
                    [](std::string_view x) { return !x.empty(); })) {
      if (long_rows++ == 0) first_long = lines.number();
    }
    times.push_back(*t);
    row_lines.push_back(lines.number());
    for (size_t m = 0; m < markers; ++m) {
      double xyz[3];
      if (const std::optional<std::string> e = internal::ParseMarkerFields(
              f, 2 + 3 * m, to_mm, labels[m], xyz, &steps[m], text.data())) {
        return LineError(source, lines.number(), *e);
      }
      coords.insert(coords.end(), xyz, xyz + 3);
    }
  }
  const size_t rows = times.size();
  if (short_rows > 0)
    warn(labels_at, std::to_string(short_rows) +
                        " rows are shorter than the labels; the missing fields are gaps");
  if (long_rows > 0) {
    warn(first_long, std::to_string(long_rows) + " rows have unlabelled columns beyond the " +
                         std::to_string(markers) + " labelled markers; those columns are dropped");
  }
  if (const std::optional<double> n = ParseFiniteDouble(header["NumMarkers"]);
      n && *n != static_cast<double>(markers)) {
    warn(3, "NumMarkers says " + header["NumMarkers"] + " but " + std::to_string(markers) +
                " markers are labelled; following the labels");
  }
  if (const std::optional<double> n = ParseFiniteDouble(header["NumFrames"]);
      n && *n != static_cast<double>(rows)) {
    warn(3, "NumFrames says " + header["NumFrames"] + " but the file holds " +
                std::to_string(rows) + " rows; following the rows");
  }

  // The rate: DataRate, unless the time column steps at another rate (more than the 5 % that
  // times printed to a few decimals can account for).
  double rate = *data_rate;
  if (rows >= 2) {
    std::vector<double> steps(rows - 1);
    for (size_t i = 0; i + 1 < rows; ++i) steps[i] = times[i + 1] - times[i];
    const size_t middle = (steps.size() - 1) / 2;
    std::nth_element(steps.begin(), steps.begin() + static_cast<long>(middle), steps.end());
    const double step = steps[middle];
    if (!(step > 0.0))
      return LineError(source, row_lines[1], "field 2 (Time): times must increase from row to row");
    if (std::abs(step * rate - 1.0) > 0.05) {
      double r = 1.0 / step;
      if (std::abs(r - std::round(r)) < 1e-3 * r) r = std::round(r);
      if (!internal::IsSaneFrameRate(r)) {
        return LineError(source, row_lines[1],
                         "field 2 (Time): the Time column steps " + Readable(step) + " s (" +
                             Readable(r) + " Hz); expected a frame rate in " +
                             internal::SaneFrameRateRange());
      }
      warn(row_lines[1], "the Time column steps " + SecondsText(step) + " s (" + Readable(r) +
                             " Hz) but DataRate says " + Readable(*data_rate) +
                             "; following the Time column");
      rate = r;
    }
  }
  // Each row goes to the frame of the grid nearest its time; a row between frames is
  // skipped, a frame without a row is a gap.
  Take& take = out.take;
  take.source_format = "TRC";
  take.frame_rate_hz = rate;
  take.frame_number_base = 1;
  constexpr int64_t kSkipped = std::numeric_limits<int64_t>::min();
  std::vector<int64_t> frame_of(rows, kSkipped);
  size_t off_grid = 0, first_off_grid = 0;
  int64_t previous = kSkipped;
  for (size_t i = 0; i < rows; ++i) {
    const double position = times[i] * rate;
    if (!(std::abs(position) < 1e12)) {
      return LineError(source, row_lines[i],
                       "field 2 (Time): " + SecondsText(times[i]) + " s is out of range");
    }
    const int64_t k = std::llround(position);
    if (i > 0 && !(times[i] > times[i - 1])) {
      return LineError(source, row_lines[i],
                       "field 2 (Time): " + SecondsText(times[i]) +
                           " s does not come after the previous row's " +
                           SecondsText(times[i - 1]) + " s");
    }
    // Off the grid, or on a frame an earlier row already holds.
    if (std::abs(position - static_cast<double>(k)) > 0.25 || k <= previous) {
      if (off_grid++ == 0) first_off_grid = row_lines[i];
      continue;
    }
    frame_of[i] = previous = k;
  }
  if (off_grid > 0) {
    warn(first_off_grid,
         std::to_string(off_grid) + " rows have times between the frames of the " + Readable(rate) +
             " Hz grid (or on a frame an earlier row holds); those rows are skipped");
  }
  int64_t first_frame = 0, last_frame = -1;
  bool any = false;
  for (size_t i = 0; i < rows; ++i) {
    if (frame_of[i] == kSkipped) continue;
    if (!any) first_frame = frame_of[i];
    any = true;
    last_frame = frame_of[i];
  }
  take.first_frame = first_frame;
  const int64_t frames = last_frame - first_frame + 1;
  // Frames without rows become gaps, but a time column that jumps far ahead is an error.
  const int64_t held = static_cast<int64_t>(rows - off_grid);
  const int64_t empty = frames - held;
  const int64_t width = std::max<int64_t>(1, static_cast<int64_t>(markers));
  if (frames > kMaxFramesPerRow * static_cast<int64_t>(rows) + kMaxFramesSlack ||
      empty > (kMaxFramesPerRow * held * width + kMaxGapSamples) / width) {
    return LineError(source, row_lines.back(),
                     "field 2 (Time): the " + std::to_string(rows) + " rows span " +
                         std::to_string(frames) + " frames of the " + Readable(rate) +
                         " Hz grid; the Time column jumps");
  }
  if (empty > 0) {
    warn(labels_at, std::to_string(empty) + " frames of the grid have no row; they are gaps");
  }
  for (size_t m = 0; m < markers; ++m) {
    Track t;
    t.name = labels[m];
    t.quantum_mm = steps[m].Mm(to_mm);
    t.positions_mm.setConstant(frames, 3, kNaN);
    for (size_t i = 0; i < rows; ++i) {
      if (frame_of[i] == kSkipped) continue;
      const double* v = &coords[(i * markers + m) * 3];
      t.positions_mm.row(frame_of[i] - first_frame) << v[0], v[1], v[2];
    }
    take.tracks.push_back(std::move(t));
  }
  // MocapCaptureSigmaMm (written by a cleanup, see FormatTrc): one sigma per marker.
  if (header.count(kCaptureSigmaField)) {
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
      warn(3, std::string(kCaptureSigmaField) + " should hold one sigma from 0 to " +
                  Readable(kMaxCaptureSigmaMm) + " mm per marker (" +
                  std::to_string(take.tracks.size()) + "), found '" +
                  Shortened(header[kCaptureSigmaField]) + "'; ignored");
    }
  }
  take.properties.emplace_back("units", units);
  if (first.size() > 3) take.properties.emplace_back("trc.PathFileName", std::string(first[3]));
  for (const char* key : kKeptFields) {
    if (header.count(key)) take.properties.emplace_back(std::string("trc.") + key, header[key]);
  }
  return out;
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
  for (const Track& t : take.tracks) out += "\t" + t.name + "\t\t";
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
  // Take::Validate holds the rate to (0, kMaxFrameRateHz], as every reader does.
  return WriteFileAtomically(path,
                             FormatTrc(take, std::filesystem::path(path).filename().string()));
}

}  // namespace mocap
