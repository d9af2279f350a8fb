#include "mocap/io/csv.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "internal/number_text.h"
#include "internal/text_lines.h"
#include "mocap/io/atomic_file.h"

namespace mocap {
namespace {

using internal::AppendShortest;
using internal::IsNanText;
using internal::ParseFiniteDouble;
using internal::TrimSpaces;

constexpr char kRateKey[] = "frame_rate_hz";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One column group of the header: a marker's x, y, z (and residual) field indices.
struct MarkerColumns {
  std::string name;
  size_t x = 0;
  bool has_residual = false;
};

Status ParseError(const std::string& source, size_t line, const std::string& what) {
  return {ErrorCode::kParseError, source + ":" + std::to_string(line) + ": " + what};
}

std::string Quote(std::string_view s) { return "'" + std::string(s.substr(0, 40)) + "'"; }

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() > suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

Result<std::vector<MarkerColumns>> ParseHeader(const std::vector<std::string_view>& f,
                                               const std::string& source, size_t line) {
  if (f.size() < 2 || f[0] != "frame" || f[1] != "time_s") {
    return ParseError(source, line, "expected the header to start with 'frame,time_s', found " +
                                        Quote(f.empty() ? "" : f[0]));
  }
  std::vector<MarkerColumns> markers;
  for (size_t i = 2; i < f.size();) {
    if (!EndsWith(f[i], "_x")) {
      return ParseError(source, line, "header field " + std::to_string(i + 1) +
                                          ": expected a marker column NAME_x, found " + Quote(f[i]));
    }
    MarkerColumns m;
    m.name = std::string(f[i].substr(0, f[i].size() - 2));
    m.x = i;
    for (const char* axis : {"_y", "_z"}) {
      ++i;
      const std::string expected = m.name + axis;
      if (i >= f.size() || f[i] != expected) {
        return ParseError(source, line, "header field " + std::to_string(i + 1) + ": expected " +
                                            Quote(expected) + " after " + Quote(m.name + "_x") +
                                            ", found " + (i < f.size() ? Quote(f[i]) : "the end of the line"));
      }
    }
    ++i;
    if (i < f.size() && f[i] == m.name + "_residual") {
      m.has_residual = true;
      ++i;
    }
    markers.push_back(std::move(m));
  }
  return markers;
}

}  // namespace

Result<TakeRead> ParseCsv(std::string_view text, const std::string& source) {
  TakeRead out;
  Take& take = out.take;
  internal::TextLines lines(text);
  std::string_view line;

  std::optional<double> rate;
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
    const std::string value(colon == std::string_view::npos ? "" : TrimSpaces(comment.substr(colon + 1)));
    if (key == kRateKey) {
      const std::optional<double> r = ParseFiniteDouble(value);
      if (!r || *r <= 0.0) {
        return ParseError(source, lines.number(), "expected a positive frame rate after '# frame_rate_hz:', found " +
                                               Quote(value));
      }
      rate = *r;
    } else {
      take.properties.emplace_back(key, value);
    }
  }
  if (!have_header) return ParseError(source, lines.number(), "expected a header row 'frame,time_s,...', found none");
  const size_t header_line = lines.number();
  Result<std::vector<MarkerColumns>> header = ParseHeader(internal::SplitTrimmed(line, ','), source, header_line);
  if (!header.ok()) return header.status();
  const std::vector<MarkerColumns>& markers = *header;
  const size_t field_count = internal::SplitTrimmed(line, ',').size();

  // Row-major staging: per row, x y z (and residual) per marker.
  std::vector<int64_t> frames;
  std::vector<double> times, values;
  std::vector<size_t> row_lines;
  size_t partial_samples = 0, first_partial_line = 0;
  while (lines.Next(&line)) {
    if (TrimSpaces(line).empty()) continue;
    const std::vector<std::string_view> f = internal::SplitTrimmed(line, ',');
    if (f.size() != field_count) {
      return ParseError(source, lines.number(), "expected " + std::to_string(field_count) +
                                             " fields as in the header (line " + std::to_string(header_line) +
                                             "), found " + std::to_string(f.size()));
    }
    int64_t frame = 0;
    const auto fr = std::from_chars(f[0].data(), f[0].data() + f[0].size(), frame);
    if (fr.ec != std::errc() || fr.ptr != f[0].data() + f[0].size() || f[0].empty()) {
      return ParseError(source, lines.number(), "field 1 ('frame'): expected a whole frame number, found " + Quote(f[0]));
    }
    if (!frames.empty() && frame != frames.back() + 1) {
      return ParseError(source, lines.number(), "field 1 ('frame'): expected frame " + std::to_string(frames.back() + 1) +
                                             " (frames must be consecutive; write a gap as empty fields), found " +
                                             std::to_string(frame));
    }
    const std::optional<double> t = ParseFiniteDouble(f[1]);
    if (!t) return ParseError(source, lines.number(), "field 2 ('time_s'): expected a time in seconds, found " + Quote(f[1]));
    frames.push_back(frame);
    times.push_back(*t);
    row_lines.push_back(lines.number());
    for (const MarkerColumns& m : markers) {
      double xyz[3];
      int missing = 0;
      for (int a = 0; a < 3; ++a) {
        const std::string_view field = f[m.x + static_cast<size_t>(a)];
        if (field.empty() || IsNanText(field)) {
          xyz[a] = kNaN;
          ++missing;
          continue;
        }
        const std::optional<double> v = ParseFiniteDouble(field);
        if (!v) {
          return ParseError(source, lines.number(), "field " + std::to_string(m.x + static_cast<size_t>(a) + 1) + " ('" +
                                                 m.name + "_" + "xyz"[a] + "'): expected a number in mm, " +
                                                 "an empty field or NaN, found " + Quote(field));
        }
        xyz[a] = *v;
      }
      if (missing > 0 && missing < 3) {
        if (partial_samples++ == 0) first_partial_line = lines.number();
        xyz[0] = xyz[1] = xyz[2] = kNaN;
      }
      values.insert(values.end(), xyz, xyz + 3);
      if (m.has_residual) {
        const std::string_view field = f[m.x + 3];
        double r = kNaN;
        if (!field.empty() && !IsNanText(field)) {
          const std::optional<double> v = ParseFiniteDouble(field);
          if (!v) {
            return ParseError(source, lines.number(), "field " + std::to_string(m.x + 4) + " ('" + m.name +
                                                   "_residual'): expected a number, found " + Quote(field));
          }
          r = *v;
        }
        values.push_back(r);
      }
    }
  }
  if (partial_samples > 0) {
    out.warnings.push_back(source + ":" + std::to_string(first_partial_line) + ": " +
                           std::to_string(partial_samples) +
                           " samples have only some of x, y, z; each is read as a gap");
  }

  const size_t rows = frames.size();
  // Every row's time must be its frame number over the rate, within `tolerance_s`.
  auto check_times = [&](double r, double tolerance_s) -> Status {
    for (size_t i = 0; i < rows; ++i) {
      const double expected = static_cast<double>(frames[i]) / r;
      if (std::abs(times[i] - expected) > tolerance_s + 1e-9 * std::abs(expected)) {
        return ParseError(source, row_lines[i], "field 2 ('time_s'): expected frame/rate = " +
                                                    std::to_string(expected) + " s at " + std::to_string(r) +
                                                    " Hz, found " + std::to_string(times[i]));
      }
    }
    return Status::Ok();
  };
  if (!rate) {
    if (rows < 2) {
      return ParseError(source, header_line, "cannot tell the frame rate from fewer than two rows; add a line "
                                             "'# frame_rate_hz: R' before the header");
    }
    // The median step first: one bad row cannot move it, so that row is the one reported.
    std::vector<double> steps(rows - 1);
    for (size_t i = 0; i + 1 < rows; ++i) steps[i] = times[i + 1] - times[i];
    const size_t middle = (steps.size() - 1) / 2;  // the lower median
    std::nth_element(steps.begin(), steps.begin() + static_cast<long>(middle), steps.end());
    const double step = steps[middle];
    if (!(step > 0.0)) {
      return ParseError(source, row_lines[1], "field 2 ('time_s'): times must increase from row to row");
    }
    Status coarse = check_times(1.0 / step, 1e-3 * step);
    if (!coarse.ok()) return coarse;
    // Then the first-to-last estimate, the most precise one, snapped to a whole number of Hz
    // when it is one to rounding.
    double r = static_cast<double>(frames.back() - frames.front()) / (times.back() - times.front());
    if (std::abs(r - std::round(r)) < 1e-9 * r) r = std::round(r);
    rate = r;
  }
  Status fine = check_times(*rate, 1e-6);
  if (!fine.ok()) return fine;
  take.frame_rate_hz = *rate;
  take.first_frame = rows > 0 ? frames.front() : 0;
  size_t stride = 0;
  for (const MarkerColumns& m : markers) stride += m.has_residual ? 4 : 3;
  size_t offset = 0;
  for (const MarkerColumns& m : markers) {
    Track track;
    track.name = m.name;
    track.positions_mm.resize(static_cast<Eigen::Index>(rows), 3);
    if (m.has_residual) track.residuals.resize(static_cast<Eigen::Index>(rows));
    for (size_t i = 0; i < rows; ++i) {
      const double* v = &values[i * stride + offset];
      track.positions_mm.row(static_cast<Eigen::Index>(i)) << v[0], v[1], v[2];
      if (m.has_residual) track.residuals[static_cast<Eigen::Index>(i)] = v[3];
    }
    offset += m.has_residual ? 4 : 3;
    take.tracks.push_back(std::move(track));
  }
  return out;
}

Result<TakeRead> ReadCsv(const std::string& path) {
  Result<std::string> text = ReadFileToString(path);
  if (!text.ok()) return text.status();
  return ParseCsv(*text, path);
}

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
  for (const auto& [key, value] : take.properties) {
    out += "# " + one_line(key) + ": " + one_line(value) + "\n";
  }
  out += "frame,time_s";
  for (const Track& t : take.tracks) {
    out += "," + t.name + "_x," + t.name + "_y," + t.name + "_z";
    if (t.residuals.size() != 0) out += "," + t.name + "_residual";
  }
  out += '\n';
  out.reserve(out.size() + static_cast<size_t>(take.FrameCount()) * (16 + 40 * take.tracks.size()));
  for (int64_t i = 0; i < take.FrameCount(); ++i) {
    out += std::to_string(take.first_frame + i);
    out += ',';
    AppendShortest(&out, take.Time(i));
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
