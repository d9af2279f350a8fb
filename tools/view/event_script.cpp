#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "events.h"
#include "mocap/io/atomic_file.h"

namespace mocap::view {
namespace {

constexpr double kMaxCoordinatePx = 1e6;  // beyond any picture (16384 px a side)
constexpr double kMaxWaitMs = 3.6e6;      // an hour
constexpr size_t kShownBytes = 32;        // of a word echoed in a message
constexpr const char* kByteOrderMark = "\xEF\xBB\xBF";

// A word of the script as a message shows it: bytes that are not printable ASCII escaped
// (\x00), and a long word cut to its first kShownBytes bytes and its length.
std::string Shown(const std::string& word) {
  std::string out;
  const size_t shown = std::min(word.size(), kShownBytes);
  for (size_t i = 0; i < shown; ++i) {
    const auto c = static_cast<unsigned char>(word[i]);
    if (c >= 0x20 && c < 0x7f)
      out += static_cast<char>(c);
    else
      out += fmt::format("\\x{:02x}", c);
  }
  if (shown < word.size()) out += fmt::format("... ({} bytes)", word.size());
  return out;
}

// One line's words, read with the line's number for messages.
class LineReader {
 public:
  LineReader(const std::string& source, int line, std::vector<std::string> words)
      : source_(source), line_(line), words_(std::move(words)) {}

  Status Error(const std::string& what) const {
    return Status(ErrorCode::kParseError, fmt::format("{}:{}: {}", source_, line_, what));
  }
  Result<double> Number(size_t i, const char* what, double limit) const {
    if (i >= words_.size()) return Error(fmt::format("missing {} (expected a number)", what));
    // strtod, not stod: a number too small for a double (1e-320) is that number rounded
    // (stod throws out_of_range on it), and a word strtod stops short of is no number.
    const char* begin = words_[i].c_str();
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    const size_t used = static_cast<size_t>(end - begin);
    if (used != words_[i].size() || !(std::abs(v) <= limit))
      return Error(
          fmt::format("{} '{}' is not a number within +-{:g}", what, Shown(words_[i]), limit));
    return v;
  }
  Result<Modifiers> ModifiersFrom(size_t first) const {
    Modifiers m;
    for (size_t i = first; i < words_.size(); ++i) {
      if (words_[i] == "shift")
        m.shift = true;
      else if (words_[i] == "ctrl")
        m.ctrl = true;
      else if (words_[i] == "alt")
        m.alt = true;
      else
        return Error(
            fmt::format("'{}' is not a modifier (expected shift, ctrl or alt)", Shown(words_[i])));
    }
    return m;
  }
  Result<InputEvent> Mouse(EventKind kind) const {
    InputEvent e;
    e.kind = kind;
    Result<double> x = Number(1, "X", kMaxCoordinatePx);
    if (!x.ok()) return x.status();
    Result<double> y = Number(2, "Y", kMaxCoordinatePx);
    if (!y.ok()) return y.status();
    e.px = Eigen::Vector2d(*x, *y);
    size_t next = 3;
    if (kind == EventKind::kWheel) {
      Result<double> n = Number(3, "NOTCHES", 1e3);
      if (!n.ok()) return n.status();
      e.wheel_notches = *n;
      next = 4;
    }
    Result<Modifiers> m = ModifiersFrom(next);
    if (!m.ok()) return m.status();
    e.modifiers = *m;
    return e;
  }
  Result<InputEvent> Key() const {
    if (words_.size() != 2) return Error("expected 'key K' (one key: a character or a key name)");
    static const std::pair<const char*, int> names[] = {
        {"esc", kKeyEscape},  {"enter", kKeyEnter},  {"space", ' '},     {"left", kKeyLeft},
        {"right", kKeyRight}, {"up", kKeyUp},        {"down", kKeyDown}, {"home", kKeyHome},
        {"end", kKeyEnd},     {"delete", kKeyDelete}};
    InputEvent e;
    e.kind = EventKind::kKey;
    const std::string& k = words_[1];
    if (k.size() == 1 && k[0] > ' ' && k[0] < 127) {
      e.key = k[0];
      return e;
    }
    for (const auto& [name, code] : names) {
      if (k == name) {
        e.key = code;
        return e;
      }
    }
    return Error(fmt::format(
        "'{}' is not a key (expected one printable character, or esc, enter, space, left, "
        "right, up, down, home, end, delete)",
        Shown(k)));
  }
  Result<InputEvent> Wait() const {
    if (words_.size() != 2) return Error("expected 'wait MS'");
    Result<double> ms = Number(1, "MS", kMaxWaitMs);
    if (!ms.ok()) return ms.status();
    if (*ms < 0) return Error("wait MS must not be negative");
    InputEvent e;
    e.kind = EventKind::kWait;
    e.wait_ms = *ms;
    return e;
  }
  Result<InputEvent> Parse() const {
    const std::string& verb = words_[0];
    if (verb == "down") return Mouse(EventKind::kDown);
    if (verb == "move") return Mouse(EventKind::kMove);
    if (verb == "up") return Mouse(EventKind::kUp);
    if (verb == "wheel") return Mouse(EventKind::kWheel);
    if (verb == "key") return Key();
    if (verb == "wait") return Wait();
    return Error(fmt::format("'{}' is not an event (expected down, move, up, key, wheel or wait)",
                             Shown(verb)));
  }

 private:
  const std::string& source_;
  int line_;
  std::vector<std::string> words_;
};

}  // namespace

Result<std::vector<InputEvent>> ParseEventScript(const std::string& text,
                                                 const std::string& source) {
  std::vector<InputEvent> events;
  // A UTF-8 byte order mark at the start (as some editors write) is not part of the script.
  const size_t bom = text.compare(0, 3, kByteOrderMark) == 0 ? 3 : 0;
  std::istringstream in(text.substr(bom));
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words_in(line);
    std::vector<std::string> words;
    for (std::string w; words_in >> w;) words.push_back(w);
    if (words.empty()) continue;
    Result<InputEvent> e = LineReader(source, number, std::move(words)).Parse();
    if (!e.ok()) return e.status();
    events.push_back(*e);
  }
  return events;
}

Result<std::vector<InputEvent>> ReadEventScript(const std::string& path) {
  Result<std::string> text = ReadFileToString(path);
  if (!text.ok())
    return Status(text.status().code(), text.status().message() + " (the event script)");
  return ParseEventScript(*text, path);
}

}  // namespace mocap::view
