// The viewer's input events, as one type for the window's mouse and key callbacks and for a
// script's lines, so that both run through the same handler (controller.h). Positions are
// the frame's pixels (x right, y down, (0, 0) the top-left corner).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mocap/status.h"

namespace mocap::view {

enum class EventKind {
  kDown,   // the left mouse button pressed
  kMove,   // the mouse moved (with or without the button)
  kUp,     // the left button released
  kKey,    // a key
  kWheel,  // the mouse wheel turned by `wheel_notches` (positive: away from the user, zoom in)
  kWait,   // time passing (`wait_ms`): playback moves on by as much
};

struct Modifiers {
  bool shift = false;
  bool ctrl = false;
  bool alt = false;
};

// The keys that are not characters; a character key is its code (ASCII).
enum SpecialKey : int {
  kKeyEscape = 27,
  kKeyEnter = 13,
  kKeyLeft = 0x10000,
  kKeyRight,
  kKeyUp,
  kKeyDown,
  kKeyHome,
  kKeyEnd,
  kKeyDelete,
};

struct InputEvent {
  EventKind kind = EventKind::kMove;
  Eigen::Vector2d px = Eigen::Vector2d::Zero();  // kDown, kMove, kUp, kWheel
  Modifiers modifiers;
  int key = 0;               // kKey: a character or a SpecialKey
  double wheel_notches = 0;  // kWheel
  double wait_ms = 0;        // kWait
};

// A script of events (the format is in docs/commands.md): one event per line,
//   down X Y [shift] [ctrl] [alt]   move X Y [...]   up X Y [...]
//   key K      (a character, or esc, enter, space, left, right, up, down, home, end)
//   wheel X Y NOTCHES [...]         wait MS
// with `#` starting a comment and blank lines ignored; an empty script is valid. An error
// names `source`, the line and what was expected there.
Result<std::vector<InputEvent>> ParseEventScript(const std::string& text,
                                                 const std::string& source);
Result<std::vector<InputEvent>> ReadEventScript(const std::string& path);

}  // namespace mocap::view
