// What `mocap view` is asked on its command line. The program parses it (command_view.cpp)
// and the drawing part runs it (tools/view/view_command.cpp, behind drawing.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "flag_values.h"

namespace mocap::tool {

struct ViewArgs {
  ReadFlags read_flags;  // --units, --bvh-unit-mm
  std::string input, edits, save_edits, output, script, screenshot, state_json;
  std::string view = "perspective", up;
  std::vector<std::string> markers;
  std::optional<double> time_s;
  int width_px = 1280, height_px = 800;
  FitFlags fit;
};

}  // namespace mocap::tool
