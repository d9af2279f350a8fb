// JSON as the tool writes it: every string (values and keys) made UTF-8 by ToUtf8 first
// (mocap/io/utf8.h: labels are bytes; bytes that are not UTF-8 are read as Latin-1), so no
// marker name can make the writer throw.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace mocap::tool {

std::string DumpJson(const nlohmann::ordered_json& j, int indent);
std::string DumpJson(const nlohmann::json& j, int indent);

// Text of a JSON value for a message, cut to `max_chars` (so a huge or deep value cannot
// flood the message).
std::string JsonSnippet(const nlohmann::json& j, size_t max_chars = 80);

// Nesting deeper than this in an edit list, manifest or settings file is an error.
constexpr int kMaxJsonDepth = 64;

// The byte offset where the text's nesting of arrays and objects first passes `max_depth`,
// or -1. Strings are skipped, so brackets inside them do not count.
long JsonDepthExceededAt(const std::string& text, int max_depth = kMaxJsonDepth);

}  // namespace mocap::tool
