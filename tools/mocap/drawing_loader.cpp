// build/bin/mocap's side of the drawing plugin (drawing.h): plots.h's drawing calls and
// `mocap view`'s run, each forwarded to mocap_drawing.so, opened on first use.
#include <dlfcn.h>
#include <fmt/core.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <utility>

#include "drawing.h"
#include "drawing_plugin_check.h"
#include "plots.h"

#ifndef MOCAP_DRAWING_PLUGIN_DIR
#define MOCAP_DRAWING_PLUGIN_DIR "../lib/mocap"
#endif

namespace mocap::tool {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPluginFile = "mocap_drawing.so";

// The program's own directory, from /proc/self/exe (argv[0] may be a bare name on PATH).
std::string ProgramDir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : self.parent_path().string();
}

// The plugin's path, and whether MOCAP_DRAWING_PLUGIN gave it. A relative value is taken
// from the current folder (dlopen would search the system's library path for a bare name).
std::pair<std::string, bool> PluginPath() {
  if (const char* path = std::getenv("MOCAP_DRAWING_PLUGIN"); path != nullptr && *path != '\0') {
    std::error_code ec;
    const fs::path absolute = fs::absolute(path, ec);
    return {ec ? std::string(path) : absolute.lexically_normal().string(), true};
  }
  return {(fs::path(ProgramDir()) / MOCAP_DRAWING_PLUGIN_DIR / kPluginFile).lexically_normal(),
          false};
}

// Empty when `api` is this build's interface, else why not (after the plugin's path).
std::string CheckApi(const void* api_bytes) {
  const auto* api = static_cast<const DrawingApi*>(api_bytes);
  const DrawingApi ours = ThisBuildsDrawingApi();
  if (api->abi != ours.abi || api->plot_request_size != ours.plot_request_size ||
      api->view_args_size != ours.view_args_size || api->write_plots == nullptr ||
      api->write_index_page == nullptr || api->run_view == nullptr) {
    return "is from another build of mocap (its interface or the sizes of the types it takes "
           "differ from this program's); rebuild or reinstall both together";
  }
  return "";
}

// The entry's interface, called through the entry's own type: empty when it is this
// build's, else why not (after the plugin's path). The child's probe and the load share it.
using Entry = const DrawingApi* (*)();
std::string CheckEntry(void* symbol) {
  const DrawingApi* api = reinterpret_cast<Entry>(symbol)();
  if (api == nullptr) return "gave no interface";
  return CheckApi(api);
}

// The file checked (drawing_plugin_check.h): its headers, then a load in a child process,
// so that a file that would crash or hang the loader stops the command with a message.
Status CheckBeforeLoading(const std::string& path) {
  if (Status s = CheckPluginFile(path, kDrawingEntry); !s.ok()) return s;
  return ProbePluginInChild(path, kDrawingEntry, &CheckEntry);
}

Result<const DrawingApi*> Open() {
  const auto [path, from_environment] = PluginPath();
  const std::string what =
      "the drawing part of mocap (pictures and the viewer) could not be loaded";
  const std::string where = from_environment ? " (MOCAP_DRAWING_PLUGIN names it)"
                                             : " (it is built and installed with the program; "
                                               "set MOCAP_DRAWING_PLUGIN to its path if it was "
                                               "moved)";
  if (Status s = CheckBeforeLoading(path); !s.ok())
    return Status(ErrorCode::kIoError, what + ": " + s.message() + where);
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* reason = ::dlerror();
    return Status(ErrorCode::kIoError,
                  what + ": " + (reason != nullptr ? reason : path + ": unknown reason") + where);
  }
  void* entry = ::dlsym(handle, kDrawingEntry);
  if (entry == nullptr) {
    return Status(ErrorCode::kIoError, what + ": " + path + " has no " +
                                           std::string(kDrawingEntry) +
                                           " (not a mocap drawing plugin)");
  }
  if (std::string why = CheckEntry(entry); !why.empty())
    return Status(ErrorCode::kIoError, what + ": " + path + " " + why);
  return reinterpret_cast<Entry>(entry)();  // the handle stays open for the process's life
}

}  // namespace

Result<const DrawingApi*> LoadDrawing() {
  static std::once_flag once;
  static Result<const DrawingApi*> loaded = Status(ErrorCode::kIoError, "not loaded yet");
  std::call_once(once, [] { loaded = Open(); });
  return loaded;
}

Status DrawingAvailable() { return LoadDrawing().status(); }

Result<PlotSet> WritePlots(const PlotRequest& request) {
  Result<const DrawingApi*> api = LoadDrawing();
  if (!api.ok()) return api.status();
  return (*api)->write_plots(request);
}

Status WriteIndexPage(const std::string& path, const std::string& title, std::vector<IndexRow> rows,
                      OutputFiles* outputs) {
  Result<const DrawingApi*> api = LoadDrawing();
  if (!api.ok()) return api.status();
  return (*api)->write_index_page(path, title, std::move(rows), outputs);
}

int RunViewCommand(const ViewArgs& args) {
  Result<const DrawingApi*> api = LoadDrawing();
  if (!api.ok()) {
    fmt::print(stderr, "mocap view: {}\n", api.status().message());
    return 1;
  }
  return (*api)->run_view(args);
}

}  // namespace mocap::tool
