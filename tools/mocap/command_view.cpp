// mocap view IN [--edits E.json] [--save-edits OUT.json] [-o OUT] [--marker NAME]... [--time T]
//               [--view front|side|top|perspective] [--up y|z] [--width PX] [--height PX]
//               [--script EVENTS.txt] [--screenshot OUT.png] [--state-json OUT.json]
// The interactive editor (tools/view/): the take fitted as `mocap edit` fits it, the edit
// list applied, shown in a window; drags add edits to the list. With --script, or without
// a display, no window opens: the script's events go through the same handler. At the end
// (quit, or the script's last event) the edit list, the last frame, the state and the
// edited take are written as asked, each atomically. The command line is parsed here; the
// run is the drawing plugin's (drawing.h), loaded only now.
#include <memory>

#include "cli_checks.h"
#include "commands.h"
#include "drawing.h"
#include "fit_flags.h"
#include "read_options.h"
#include "run_guard.h"
#include "view_args.h"

namespace mocap::tool {

Command AddView(CLI::App& app) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* sub = app.add_subcommand(
      "view",
      "The interactive editor: see the take, drag it, save the edit list (docs/commands.md)");
  sub->add_option("input", args->input, "Input take")->required();
  sub->add_option("--edits", args->edits, "An edit list to start from (JSON, docs/edit-list.md)");
  sub->add_option("--save-edits", args->save_edits,
                  "Write the edit list here after every committed edit and on quit");
  sub->add_option(
      "-o,--output", args->output,
      "At the end, the edited take as `mocap edit` writes it (format from the extension)");
  sub->add_option("--marker", args->markers, "Select this marker (repeatable)");
  sub->add_option("--time", args->time_s, "The current time (s; default: the take's start)")
      ->check(Finite());
  sub->add_option("--view", args->view, "front, side, top or perspective (default)")
      ->check(CLI::IsMember({"front", "side", "top", "perspective"}));
  sub->add_option("--up", args->up, "The up axis: y or z (default: y for BVH, z otherwise)")
      ->check(CLI::IsMember({"y", "z"}));
  sub->add_option("--width", args->width_px, "The frame's width in pixels (default 1280)");
  sub->add_option("--height", args->height_px,
                  "The frame's height in pixels: scene, status line and timeline (default 800)");
  sub->add_option("--script", args->script,
                  "Replay these input events without a window (format: docs/commands.md)");
  sub->add_option("--screenshot", args->screenshot, "At the end, the last frame as PNG");
  sub->add_option("--state-json", args->state_json, "At the end, the viewer's state as JSON");
  AddFitFlags(sub, &args->fit,
              {"Fit tolerance, as for mocap edit (default: from the noise)",
               "Bridge gaps up to this long when fitting, as for mocap edit (default 0.5 s)"});
  AddReadOptions(sub, &args->read_flags);
  return [args] {
    return RunGuarded("mocap view", args->input, [&] { return RunViewCommand(*args); });
  };
}

}  // namespace mocap::tool
