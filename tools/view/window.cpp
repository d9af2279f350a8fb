#include "window.h"

#include <dlfcn.h>
#include <fmt/core.h>

#include <chrono>
#include <cstdlib>
#include <opencv2/highgui.hpp>
#include <string>

#include "renderer.h"

namespace mocap::view {
namespace {

constexpr int kPollMs = 15;

struct MouseTarget {
  Controller* controller;
  bool dirty = true;
};

Modifiers ModifiersOf(int flags) {
  Modifiers m;
  m.shift = (flags & cv::EVENT_FLAG_SHIFTKEY) != 0;
  m.ctrl = (flags & cv::EVENT_FLAG_CTRLKEY) != 0;
  m.alt = (flags & cv::EVENT_FLAG_ALTKEY) != 0;
  return m;
}

// highgui's mouse callback: the event as the controller takes it.
void OnMouse(int type, int x, int y, int flags, void* user) {
  auto* target = static_cast<MouseTarget*>(user);
  InputEvent e;
  e.px = Eigen::Vector2d(x, y);
  e.modifiers = ModifiersOf(flags);
  switch (type) {
    case cv::EVENT_LBUTTONDOWN:
      e.kind = EventKind::kDown;
      break;
    case cv::EVENT_MOUSEMOVE:
      e.kind = EventKind::kMove;
      break;
    case cv::EVENT_LBUTTONUP:
      e.kind = EventKind::kUp;
      break;
    case cv::EVENT_MOUSEWHEEL:
      e.kind = EventKind::kWheel;
      e.wheel_notches = cv::getMouseWheelDelta(flags) / 120.0;
      break;
    default:
      return;
  }
  target->controller->Handle(e);
  target->dirty = true;
}

// Why libxcb could not connect (xcb_connection_has_error's codes, xcb.h).
std::string XcbErrorText(int code) {
  switch (code) {
    case 1:
      return "no X server answers there, or it refused the connection";
    case 3:
      return "out of memory";
    case 5:
      return "the DISPLAY value cannot be parsed";
    case 6:
      return "the X server has no such screen";
  }
  return fmt::format("the X connection failed (xcb error {})", code);
}

// An X connection to `display` (empty: DISPLAY unset), made and closed; the reason when none.
std::string XcbConnectError(const std::string& display) {
  if (display.empty()) return "DISPLAY is not set";
  void* xcb = ::dlopen("libxcb.so.1", RTLD_NOW | RTLD_LOCAL);
  if (xcb == nullptr) return "libxcb.so.1, which Qt's X11 platform needs, cannot be loaded";
  using Connect = void* (*)(const char*, int*);
  using HasError = int (*)(void*);
  using Disconnect = void (*)(void*);
  auto connect = reinterpret_cast<Connect>(::dlsym(xcb, "xcb_connect"));
  auto has_error = reinterpret_cast<HasError>(::dlsym(xcb, "xcb_connection_has_error"));
  auto disconnect = reinterpret_cast<Disconnect>(::dlsym(xcb, "xcb_disconnect"));
  if (connect == nullptr || has_error == nullptr || disconnect == nullptr)
    return "libxcb.so.1 lacks xcb_connect";
  void* connection = connect(display.c_str(), nullptr);
  const int error = connection == nullptr ? 3 : has_error(connection);
  if (connection != nullptr) disconnect(connection);  // also frees a connection in error
  return error == 0 ? "" : XcbErrorText(error);
}

}  // namespace

Status CheckDisplay() {
  const char* platform = std::getenv("QT_QPA_PLATFORM");
  const std::string qpa = platform != nullptr ? platform : "";
  // Another platform (offscreen, wayland, vnc, ...) opens its windows its own way.
  if (!qpa.empty() && qpa.rfind("xcb", 0) != 0) return Status::Ok();
  const char* value = std::getenv("DISPLAY");
  const std::string display = value != nullptr ? value : "";
  const std::string why = XcbConnectError(display);
  if (why.empty()) return Status::Ok();
  return Status(ErrorCode::kIoError,
                fmt::format("cannot open a window: the X display DISPLAY={} cannot be opened ({}); "
                            "nothing was written. To run the viewer without a window, give "
                            "--script EVENTS.txt (it runs headless)",
                            display.empty() ? "(unset)" : display, why));
}

bool KeyFromHighgui(int code, InputEvent* e) {
  if (code < 0) return false;
  e->kind = EventKind::kKey;
  switch (code) {
    case 0xff51:     // GTK / X11 keysyms
    case 0x1000012:  // Qt::Key_Left
      e->key = kKeyLeft;
      return true;
    case 0xff53:
    case 0x1000014:
      e->key = kKeyRight;
      return true;
    case 0xff52:
    case 0x1000013:
      e->key = kKeyUp;
      return true;
    case 0xff54:
    case 0x1000015:
      e->key = kKeyDown;
      return true;
    case 0xff50:
    case 0x1000010:
      e->key = kKeyHome;
      return true;
    case 0xff57:
    case 0x1000011:
      e->key = kKeyEnd;
      return true;
    case 0xffff:     // X11 Delete
    case 0x1000007:  // Qt::Key_Delete
      e->key = kKeyDelete;
      return true;
  }
  const int c = code & 0xffff;
  if (c == kKeyEscape || c == kKeyEnter || c == '\n' || (c >= ' ' && c < 127)) {
    e->key = c == '\n' ? kKeyEnter : c;
    return true;
  }
  return false;
}

void ReplayEvents(const std::vector<InputEvent>& events, Controller* controller) {
  for (const InputEvent& e : events) {
    if (controller->Handle(e)) return;
  }
}

Status RunWindow(const std::string& title, ViewerState* state, Controller* controller) {
  try {
    // No toolbar or status bar (Qt): the window shows the frame pixel for pixel.
    cv::namedWindow(title, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
  } catch (const cv::Exception& e) {
    return Status(ErrorCode::kIoError, "cannot open a window: " + std::string(e.what()));
  }
  MouseTarget target{controller};
  cv::setMouseCallback(title, &OnMouse, &target);
  const auto reopen = [&] {  // after a close that asked first
    cv::namedWindow(title, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
    cv::setMouseCallback(title, &OnMouse, &target);
    target.dirty = true;
  };
  auto last = std::chrono::steady_clock::now();
  while (!controller->quit()) {
    const auto now = std::chrono::steady_clock::now();
    if (state->playing) {
      // Playback at real speed: the time that passed, as the script's `wait` gives it.
      InputEvent wait;
      wait.kind = EventKind::kWait;
      wait.wait_ms = std::chrono::duration<double, std::milli>(now - last).count();
      controller->Handle(wait);
      target.dirty = true;
    }
    last = now;
    if (target.dirty) {
      Result<RenderedFrame> frame = RenderFrame(*state);
      if (!frame.ok()) return frame.status();
      cv::imshow(title, frame->image);
      target.dirty = false;
    }
    InputEvent key;
    if (KeyFromHighgui(cv::waitKeyEx(kPollMs), &key)) {
      controller->Handle(key);
      target.dirty = true;
    }
    if (cv::getWindowProperty(title, cv::WND_PROP_VISIBLE) < 1.0) {  // closed
      if (controller->WindowClosed()) break;
      reopen();
    }
  }
  cv::destroyWindow(title);
  return Status::Ok();
}

}  // namespace mocap::view
