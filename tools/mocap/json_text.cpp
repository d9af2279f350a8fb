#include "json_text.h"

#include "mocap/io/utf8.h"

namespace mocap::tool {
namespace {

template <typename OJson>
OJson Utf8Copy(const OJson& j) {
  if (j.is_string()) return ToUtf8(j.template get_ref<const std::string&>());
  if (j.is_array()) {
    OJson out = OJson::array();
    for (const OJson& v : j) out.push_back(Utf8Copy(v));
    return out;
  }
  if (j.is_object()) {
    OJson out = OJson::object();
    for (auto it = j.begin(); it != j.end(); ++it) out[ToUtf8(it.key())] = Utf8Copy(it.value());
    return out;
  }
  return j;
}

// Whether any string in the value is not UTF-8 (most documents: none, so no copy is made).
template <typename J>
bool HasNonUtf8(const J& j) {
  if (j.is_string()) return !IsValidUtf8(j.template get_ref<const std::string&>());
  if (j.is_array()) {
    for (const J& v : j) {
      if (HasNonUtf8(v)) return true;
    }
  }
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!IsValidUtf8(it.key()) || HasNonUtf8(it.value())) return true;
    }
  }
  return false;
}

template <typename J>
std::string Dump(const J& j, int indent) {
  return HasNonUtf8(j) ? Utf8Copy(j).dump(indent) : j.dump(indent);
}

}  // namespace

std::string DumpJson(const nlohmann::ordered_json& j, int indent) { return Dump(j, indent); }
std::string DumpJson(const nlohmann::json& j, int indent) { return Dump(j, indent); }

std::string JsonSnippet(const nlohmann::json& j, size_t max_chars) {
  std::string text = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (text.size() > max_chars) text = text.substr(0, max_chars) + "...";
  return text;
}

long JsonDepthExceededAt(const std::string& text, int max_depth) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return static_cast<long>(i);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return -1;
}

}  // namespace mocap::tool
