// The drawing part of mocap: the pictures (plots.h, on the plot layer and OpenCV) and the
// interactive editor (tools/view/, OpenCV highgui). OpenCV and its image codecs bring about
// 150 shared libraries (GDAL, poppler, HDF5, Qt, ...) whose loading took 0.15 s, longer than
// most commands' own work, so build/bin/mocap does not link them: they are a plugin,
// mocap_drawing.so, which the program opens the first time it draws (drawing_loader.cpp).
//
// Where the program looks: $MOCAP_DRAWING_PLUGIN when set (the plugin's path), else
// kDrawingPluginDir relative to the program's own directory: ../lib/mocap in the build tree
// and in an installed tree alike. The Python module, the tests and the benchmarks link the
// drawing directly instead (mocap_plots), and these calls then never load anything.
#pragma once

#include <string>
#include <vector>

#include "mocap/io/output_files.h"
#include "mocap/status.h"
#include "plots.h"
#include "view_args.h"

namespace mocap::tool {

// What the plugin gives. The program and the plugin are built together; `abi` and the sizes
// guard against a plugin of another build (a mismatch is an error naming both).
struct DrawingApi {
  int abi = 0;
  size_t plot_request_size = 0, view_args_size = 0;
  Result<PlotSet> (*write_plots)(const PlotRequest& request) = nullptr;
  Status (*write_index_page)(const std::string& path, const std::string& title,
                             std::vector<IndexRow> rows, OutputFiles* outputs) = nullptr;
  int (*run_view)(const ViewArgs& args) = nullptr;
};

// Bump whenever DrawingApi or a type it passes changes.
inline constexpr int kDrawingAbi = 1;

inline DrawingApi ThisBuildsDrawingApi() {
  DrawingApi api;
  api.abi = kDrawingAbi;
  api.plot_request_size = sizeof(PlotRequest);
  api.view_args_size = sizeof(ViewArgs);
  return api;
}

// The name of the plugin's one exported function, which returns its DrawingApi.
inline constexpr const char* kDrawingEntry = "mocap_drawing_api";

// build/bin/mocap only: the plugin, opened on the first call (later calls return the same).
// An error names the path tried and the loader's reason.
Result<const DrawingApi*> LoadDrawing();

// `mocap view`'s run, through the plugin (or the error that it cannot load, exit 1).
int RunViewCommand(const ViewArgs& args);

}  // namespace mocap::tool
