#include "csv_columns.h"

#include <algorithm>

#include "internal/number_text.h"
#include "internal/text_lines.h"

namespace mocap::internal {
namespace {

constexpr const char* kFrameNames[] = {"frame", "Frame", "FRAME", "Frame#", "frame#"};
constexpr const char* kTimeNames[] = {"time_s",   "time",     "Time",   "TIME",
                                      "Time (s)", "time (s)", "Time_s", "Time(s)"};

template <size_t N>
bool IsOneOf(std::string_view s, const char* const (&names)[N]) {
  return std::any_of(names, names + N, [&](const char* n) { return s == n; });
}

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() > suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// How a marker's axis columns are spelled: NAME + separator + axis letter, or NAME[k].
struct Spelling {
  std::string name;
  bool bracket = false;
  char separator = '_';
  bool upper = false;
  std::string Column(int axis) const {
    if (bracket) return name + "[" + std::to_string(axis) + "]";
    return name + separator + static_cast<char>((upper ? "XYZ" : "xyz")[axis]);
  }
};

// The spelling of a field that can start a marker (NAME_x, NAME.X, NAME[0], ...).
std::optional<Spelling> FirstAxis(std::string_view f) {
  Spelling s;
  if (EndsWith(f, "[0]")) {
    s.bracket = true;
    s.name = std::string(f.substr(0, f.size() - 3));
    return s;
  }
  if (f.size() < 3) return std::nullopt;
  const char axis = f.back(), separator = f[f.size() - 2];
  if ((axis != 'x' && axis != 'X') || (separator != '_' && separator != '.' && separator != ':')) {
    return std::nullopt;
  }
  s.separator = separator;
  s.upper = axis == 'X';
  s.name = std::string(f.substr(0, f.size() - 2));
  return s;
}

}  // namespace

const char kCsvLayouts[] =
    "frame,time_s,NAME_x,NAME_y,NAME_z[,NAME_residual] (mocap); "
    "Time,NAME_X,NAME_Y,NAME_Z (also NAME_x, NAME.x, NAME:X; optionally after a frame column); "
    "Time,NAME[0],NAME[1],NAME[2][,NAME[3]] (Kinetics Toolkit, metres); "
    "a Vicon Nexus export (first line 'Trajectories')";

std::string_view CsvField(std::string_view field) {
  field = TrimSpaces(field);
  if (field.size() >= 2 && field.front() == '"' && field.back() == '"') {
    field = TrimSpaces(field.substr(1, field.size() - 2));
  }
  return field;
}

Result<CsvColumns> ParseCsvColumns(const std::vector<std::string_view>& fields,
                                   const std::string& source, size_t line) {
  CsvColumns c;
  for (std::string_view f : fields) c.names.emplace_back(CsvField(f));
  const std::vector<std::string>& f = c.names;
  size_t i = 0;
  if (f.size() >= 2 && f[0].empty()) {
    c.index = i++;
  } else if (!f.empty() && IsOneOf(f[0], kFrameNames)) {
    c.frame = i++;
  }
  if (i >= f.size() || !IsOneOf(f[i], kTimeNames)) {
    std::string found;
    for (size_t k = 0; k < f.size() && found.size() < 60; ++k) found += (k ? "," : "") + f[k];
    return LineError(source, line,
                     std::string("cannot tell the columns apart; accepted layouts: ") +
                         kCsvLayouts + "; found " + Quote(found));
  }
  c.time = i++;
  size_t bracketed = 0;
  while (i < f.size()) {
    // Trailing empty fields (a spreadsheet's trailing commas) name nothing.
    if (std::all_of(f.begin() + static_cast<long>(i), f.end(),
                    [](const std::string& x) { return x.empty(); }))
      break;
    const std::optional<Spelling> s = FirstAxis(f[i]);
    if (!s || s->name.empty()) {
      return LineError(source, line,
                       "header field " + std::to_string(i + 1) +
                           ": expected a marker column NAME_x, found " + Quote(f[i]) +
                           " (also accepted: NAME_X, NAME.x, NAME:X, NAME[0])");
    }
    CsvMarkerColumns m;
    m.name = s->name;
    m.xyz[0] = i;
    for (int axis = 1; axis < 3; ++axis) {
      ++i;
      const std::string expected = s->Column(axis);
      if (i >= f.size() || f[i] != expected) {
        return LineError(source, line,
                         "header field " + std::to_string(i + 1) + ": expected " + Quote(expected) +
                             " after " + Quote(s->Column(axis - 1)) + ", found " +
                             (i < f.size() ? Quote(f[i]) : "the end of the line"));
      }
      m.xyz[axis] = i;
    }
    ++i;
    if (s->bracket) {
      ++bracketed;
      if (i < f.size() && f[i] == s->Column(3)) m.homogeneous = i++;
    } else if (i < f.size() && f[i] == m.name + "_residual") {
      m.residual = i++;
    }
    c.markers.push_back(std::move(m));
  }
  if (bracketed > 0 && bracketed < c.markers.size()) {
    return LineError(source, line,
                     "the header mixes NAME[0] columns (Kinetics Toolkit's layout, in metres) "
                     "with NAME_x columns; cannot tell the units of the markers apart");
  }
  c.kinetics = bracketed > 0;
  return c;
}

}  // namespace mocap::internal
