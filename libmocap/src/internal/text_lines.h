// Line-by-line reading of text files for the text formats (not installed): LF or CRLF, a
// UTF-8 byte order mark skipped, and splitting on one delimiter.
#pragma once

#include <string_view>
#include <vector>

#include "internal/number_text.h"

namespace mocap::internal {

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

 private:
  std::string_view text_;
  size_t pos_ = 0;
  size_t number_ = 0;
};

// The fields of a line, each trimmed of spaces (or not, for labels that keep theirs).
inline std::vector<std::string_view> SplitTrimmed(std::string_view line, char delimiter, bool trim = true) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  while (true) {
    const size_t at = line.find(delimiter, start);
    std::string_view f = line.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start);
    if (!f.empty() && f.back() == '\r') f.remove_suffix(1);
    fields.push_back(trim ? TrimSpaces(f) : f);
    if (at == std::string_view::npos) break;
    start = at + 1;
  }
  return fields;
}

}  // namespace mocap::internal
