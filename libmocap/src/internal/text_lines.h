// Line-by-line reading of text files for the text formats (not installed): LF or CRLF, a
// UTF-8 byte order mark skipped, and splitting on one delimiter.
#pragma once

#include <cstddef>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "internal/number_text.h"
#include "mocap/status.h"

namespace mocap::internal {

// The text formats' parse error, placed: "file:line: what".
inline Status LineError(const std::string& source, size_t line, const std::string& what) {
  return {ErrorCode::kParseError, source + ":" + std::to_string(line) + ": " + what};
}

// A field as an error message shows it: quoted, at most 40 bytes of it.
inline std::string Quote(std::string_view s) { return "'" + std::string(s.substr(0, 40)) + "'"; }

class TextLines {
 public:
  explicit TextLines(std::string_view text) : text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") text_.remove_prefix(3);
  }
  // The next line without its line ending; false at the end.
  bool Next(std::string_view* line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    *line = text_.substr(pos_, end - pos_);
    if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  // The 1-based number of the line Next() returned last.
  size_t number() const { return number_; }
  // The bytes after the line Next() returned last.
  size_t RemainingBytes() const { return pos_ >= text_.size() ? 0 : text_.size() - pos_; }
  // How many lines Next() has still to return (blank ones too): what a reader reserves.
  size_t RemainingLines() const {
    if (pos_ >= text_.size()) return 0;
    size_t count = 0;
    const char* at = text_.data() + pos_;
    const char* const end = text_.data() + text_.size();
    while (const void* found = std::memchr(at, '\n', static_cast<size_t>(end - at))) {
      ++count;
      at = static_cast<const char*>(found) + 1;
    }
    return at < end ? count + 1 : count;
  }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  size_t number_ = 0;
};

// The fields of a line, each trimmed of spaces (or not, for labels that keep theirs), into
// `fields` (cleared first): a reader reuses one vector for all its rows.
inline void SplitTrimmedInto(std::string_view line, char delimiter,
                             std::vector<std::string_view>* fields, bool trim = true) {
  fields->clear();
  size_t start = 0;
  while (true) {
    const size_t at = line.find(delimiter, start);
    std::string_view f =
        line.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start);
    if (!f.empty() && f.back() == '\r') f.remove_suffix(1);
    fields->push_back(trim ? TrimSpaces(f) : f);
    if (at == std::string_view::npos) break;
    start = at + 1;
  }
}

inline std::vector<std::string_view> SplitTrimmed(std::string_view line, char delimiter,
                                                  bool trim = true) {
  std::vector<std::string_view> fields;
  SplitTrimmedInto(line, delimiter, &fields, trim);
  return fields;
}

// The x, y, z fields of one marker, fields[first..first+2], scaled to mm. Missing, empty or
// NaN fields make the whole sample a gap (all three NaN). A field that is not a number
// gives the message for it ("field 7 (LASI Y): expected ..."), to be prefixed with the place.
// Each number's printed step goes into `step`; the fields lie in a text starting at `text`.
inline std::optional<std::string> ParseMarkerFields(const std::vector<std::string_view>& fields,
                                                    size_t first, double to_mm,
                                                    const std::string& label, double xyz[3],
                                                    DigitStep* step, const char* text) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  bool gap = false;
  for (size_t a = 0; a < 3; ++a) {
    const size_t k = first + a;
    const std::string_view field = k < fields.size() ? fields[k] : std::string_view();
    if (field.empty() || IsNanText(field)) {
      gap = true;
      continue;
    }
    const std::optional<double> v = ParseFiniteDouble(field);
    if (!v) {
      return "field " + std::to_string(k + 1) + " (" + label + " " + "XYZ"[a] +
             "): expected a number, a blank or NaN, found '" + std::string(field) + "'";
    }
    xyz[a] = *v * to_mm;
    step->See(field, text);
  }
  if (gap) xyz[0] = xyz[1] = xyz[2] = kNaN;
  return std::nullopt;
}

}  // namespace mocap::internal
