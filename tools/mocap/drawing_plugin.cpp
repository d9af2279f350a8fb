// mocap_drawing.so (drawing.h): the picture set and the viewer, behind one exported function.
// Everything else in the plugin is local (drawing_plugin.map), so its copies of the jobs
// and the library never stand in for the program's, nor the program's for its.
#include "drawing.h"
#include "plots.h"
#include "view_command.h"

extern "C" __attribute__((visibility("default"))) const mocap::tool::DrawingApi*
mocap_drawing_api() {
  static const mocap::tool::DrawingApi api = [] {
    mocap::tool::DrawingApi a = mocap::tool::ThisBuildsDrawingApi();
    a.write_plots = &mocap::tool::WritePlots;
    a.write_index_page = &mocap::tool::WriteIndexPage;
    a.run_view = &mocap::tool::RunView;
    return a;
  }();
  return &api;
}
