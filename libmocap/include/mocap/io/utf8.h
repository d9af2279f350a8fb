// Marker labels are bytes: the readers keep them exactly as the file has them and the writers
// of the same format put them back exactly. Text formats that must be UTF-8 (JSON, HTML)
// get them through ToUtf8: valid UTF-8 stays as it is, and every byte that is not part of a
// valid UTF-8 sequence is read as Latin-1 (ISO 8859-1), the encoding of older C3D files, so
// 0xE9 becomes "é" (U+00E9). NUL and other control bytes are left to the JSON or HTML
// writer's own escaping.
#pragma once

#include <string>
#include <string_view>

namespace mocap {

// Whether the bytes are well-formed UTF-8 (no overlong forms, surrogates or values past
// U+10FFFF).
bool IsValidUtf8(std::string_view bytes);

// The bytes as UTF-8, by the rule above. ToUtf8(s) == s when s is valid UTF-8.
std::string ToUtf8(std::string_view bytes);

}  // namespace mocap
