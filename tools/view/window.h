// Where the events come from: a highgui window (the Debian build's Qt backend), whose mouse
// and key callbacks become InputEvents for the controller, or a script's events replayed
// without a display. Both go through Controller::Handle, one event at a time.
#pragma once

#include <string>
#include <vector>

#include "controller.h"
#include "events.h"
#include "mocap/status.h"
#include "viewer_state.h"

namespace mocap::view {

// Replays `events` until the last one or a quit (q, Esc).
void ReplayEvents(const std::vector<InputEvent>& events, Controller* controller);

// Whether a window can be opened: Qt's platform (QT_QPA_PLATFORM; X11 through xcb unless
// it names another) and, for X11, a connection to DISPLAY made and closed as Qt's xcb
// platform makes it (libxcb, opened at run time). Without this, Qt aborts the process
// when the display cannot be opened. kIoError naming DISPLAY, the reason, and that
// --script runs the viewer without a window.
Status CheckDisplay();

// Opens a window titled `title` showing RenderFrame(state), redrawn after every event,
// until q, Esc or the window is closed. An error when no window can be opened or a frame
// cannot be drawn.
Status RunWindow(const std::string& title, ViewerState* state, Controller* controller);

// The InputEvent of a highgui key code (cv::waitKeyEx: characters, and the arrow, Home and
// End keys of the Qt and GTK backends); false for a code the viewer has no use for.
bool KeyFromHighgui(int code, InputEvent* event);

}  // namespace mocap::view
