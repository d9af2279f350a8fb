// What the steps of a text format's parser share (ParseCsv, ParseTrc; not installed): the
// text, where messages point, the lines still to read, and the take read so far with its
// warnings.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "internal/text_lines.h"
#include "mocap/io/csv.h"  // TakeRead

namespace mocap::internal {

struct TextTakeReader {
  std::string_view text;
  const std::string& source;
  TextLines lines;
  TakeRead out;

  // A warning placed at line `line` of the file: "file:line: what".
  void Warn(size_t line, const std::string& w) {
    out.warnings.push_back(source + ":" + std::to_string(line) + ": " + w);
  }
};

}  // namespace mocap::internal
