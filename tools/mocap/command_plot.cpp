// mocap plot IN --out DIR [--marker NAME]... [--edits EDITS.json [--first N]] [--time T]
//               [--view V] [--azimuth DEG] [--elevation DEG] [--distance MM] [--width PX]
//               [--tick-frames N] [--ghost-interval S]
// The diagnostic pictures of a take (plots.h): its cleanup (gap map, residuals), every
// marker's path in four views, and for the chosen markers their path (in --view), motion
// graph and residuals; with --edits, the fitted motions before and the edited ones after,
// the last edit's range and time marked. An HTML page shows them with the numbers.
#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bvh_edit.h"
#include "cli_checks.h"
#include "commands.h"
#include "edit_job.h"
#include "edit_json.h"
#include "edit_list_job.h"
#include "mocap/document/remove_samples.h"
#include "mocap/io/output_files.h"
#include "mocap/io/take_file.h"
#include "output_plan.h"
#include "plots.h"
#include "point_kinds.h"
#include "read_options.h"
#include "run_guard.h"

namespace mocap::tool {
namespace {

struct PlotArgs {
  ReadFlags read_flags;  // --units, --bvh-unit-mm
  std::string input, out, edits, view = "front";
  std::vector<std::string> markers;
  double time_s = -1.0;
  double azimuth_deg = 30.0, elevation_deg = 20.0, distance_mm = 0.0;
  int width_px = 960;
  int first = -1;  // only the first N edits
  int tick_frames = 0;
  double ghost_interval_s = 0.25;
  std::vector<std::string> rotations;  // BVH joints whose rotation paths are drawn
};

// The exit code of a run that stops at a step; empty: go on.
using Stop = std::optional<int>;

// Every --marker names a marker of the take.
Stop CheckMarkers(const PlotArgs& args, const Take& take) {
  for (const std::string& name : args.markers) {
    if (take.FindTrack(name) == nullptr) {
      fmt::print(stderr, "mocap plot: {}: no marker named '{}'\n", args.input, name);
      return 1;
    }
    if (const Track* other = NonMarkerNamed(take, name)) {
      fmt::print(stderr, "mocap plot: {}: --marker: {}\n", args.input,
                 NotAMarker(*other,
                            "the pictures draw markers (the other points are listed on the page)"));
      return 1;
    }
  }
  return std::nullopt;
}

// The pictures the flags ask for, of the take and its cleanup.
PlotRequest RequestFor(const PlotArgs& args, plot::ViewKind kind, const Take& take,
                       const CleanResult& clean) {
  PlotRequest request;
  request.dir = args.out;
  request.stem = std::filesystem::path(args.input).stem().string();
  request.title = std::filesystem::path(args.input).filename().string();
  request.input = &take;
  request.clean = &clean;
  request.markers = args.markers;
  request.current_time_s = args.time_s;
  request.view.kind = kind;
  request.view.azimuth_deg = args.azimuth_deg;
  request.view.elevation_deg = args.elevation_deg;
  if (args.distance_mm > 0.0) request.view.distance_mm = args.distance_mm;  // 0: fit all
  request.width_px = args.width_px;
  request.tick_frames = args.tick_frames;
  request.ghost_interval_s = args.ghost_interval_s;
  request.rotations = args.rotations;
  return request;
}

// --edits: the fitted motions before the edits and the edited ones after, for the request,
// which gets the last edit marked. A BVH take also gets its skeleton after the edits, as
// `mocap edit -o OUT.bvh` writes it, in `edited_bvh` (none, with a note, where that output
// would be refused).
Stop EditMotions(const PlotArgs& args, const Take& take, std::vector<MarkerMotions>* fitted,
                 std::vector<MarkerMotions>* edited, std::optional<Take>* edited_bvh,
                 PlotRequest* request) {
  Result<std::vector<Edit>> edits = ReadEdits(args.edits);
  if (!edits.ok()) {
    fmt::print(stderr, "mocap plot: {}\n", edits.status().ToString());
    return 1;
  }
  if (args.first >= 0) {
    if (static_cast<size_t>(args.first) > edits->size()) {  // as mocap edit refuses it
      fmt::print(stderr, "mocap plot: --first {}: {} holds only {} edits\n", args.first, args.edits,
                 edits->size());
      return 2;
    }
    edits->resize(static_cast<size_t>(args.first));
  }
  if (Status s = CheckEditsNameMarkers(*edits, take, args.edits); !s.ok()) {
    fmt::print(stderr, "mocap plot: {}\n", s.message());
    return 1;
  }
  Result<std::vector<MarkerMotions>> f = FitMarkerMotions(take, FitOptions{}, args.input);
  if (!f.ok()) {
    fmt::print(stderr, "mocap plot: {}\n", f.status().ToString());
    return 1;
  }
  *fitted = std::move(f).value();
  Result<EditsForPlots> after = ApplyEditsForPlots(take, *edits, *fitted, args.edits);
  if (!after.ok()) {
    fmt::print(stderr, "mocap plot: {}\n", after.status().message());
    return 1;
  }
  *edited = std::move(after->edited);
  if (after->skeleton) {
    *edited_bvh = std::move(after->skeleton);
    request->edited_bvh = &**edited_bvh;
  } else if (!after->note.empty()) {
    fmt::print(stderr, "mocap plot: note: {}\n", after->note);
  }
  MarkLastEdit(*edits, take, request);
  request->fitted = fitted;
  request->edited = edited;
  return std::nullopt;
}

int RunPlot(const PlotArgs& args) {
  Result<plot::ViewKind> kind = plot::ParseViewKind(args.view);
  if (!kind.ok()) {
    fmt::print(stderr, "mocap plot: --view: {}\n", kind.status().message());
    return 2;
  }
  OutputFiles files;
  if (Status s = PlanOutputs(&files, {{args.input, "the input take"}, {args.edits, "--edits"}}, {},
                             {{args.out, "--out"}});
      !s.ok()) {
    fmt::print(stderr, "mocap plot: {}\n", s.message());
    return RefusalExitCode(s);
  }
  if (Status s = DrawingAvailable(); !s.ok()) {
    fmt::print(stderr, "mocap plot: {}\n", s.message());
    return 1;
  }
  Result<TakeRead> read = ReadTake(args.input, ReadOptionsFromFlags(args.read_flags));
  if (!read.ok()) {
    fmt::print(stderr, "mocap plot: {}\n", read.status().ToString());
    return 1;
  }
  const Take& take = read->take;
  if (Stop stop = CheckMarkers(args, take)) return *stop;
  Result<CleanResult> clean = CleanTake(take);
  if (!clean.ok()) {
    fmt::print(stderr, "mocap plot: {}: {}\n", args.input, clean.status().message());
    return 1;
  }
  PlotRequest request = RequestFor(args, *kind, take, *clean);
  std::vector<MarkerMotions> fitted, edited;
  std::optional<Take> edited_bvh;
  if (!args.edits.empty()) {
    if (Stop stop = EditMotions(args, take, &fitted, &edited, &edited_bvh, &request)) return *stop;
  }
  request.outputs = &files;
  Result<PlotSet> set = WritePlots(request);
  Status written = set.ok() ? files.Commit() : set.status();
  if (!written.ok()) {
    fmt::print(stderr, "mocap plot: {}\n", written.ToString());
    return 1;
  }
  fmt::print(stderr, "mocap plot: {} -> {}/{} ({} pictures)\n", args.input, args.out, set->html,
             set->files.size());
  return 0;
}

}  // namespace

Command AddPlot(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* sub = app.add_subcommand(
      "plot",
      "Draw a take's diagnostic pictures and an HTML page: paths, graphs, residuals, gap map");
  sub->add_option("input", args->input, "Input take (.c3d, .trc, .bvh, .csv)")->required();
  sub->add_option("--out", args->out, "Folder for the pictures and the page")->required();
  sub->add_option(
      "--marker", args->markers,
      "A marker for the per-marker pictures (repeatable; default: the three with most work)");
  sub->add_option("--edits", args->edits, "An edit list: draw the motions before and after it");
  sub->add_option(
         "--time", args->time_s,
         "The current time (s): ghosts fade back from it (default: the edit's time, or mid-take)")
      ->check(Finite());
  sub->add_option("--view", args->view,
                  "The per-marker path view: front, side, top or perspective");
  sub->add_option("--azimuth", args->azimuth_deg,
                  "Perspective view: degrees from -y towards +x (default 30)")
      ->check(Finite());
  sub->add_option("--elevation", args->elevation_deg,
                  "Perspective view: degrees above the floor (default 20)")
      ->check(Finite());
  sub->add_option("--distance", args->distance_mm,
                  "Perspective view: camera distance in mm (default: fit all)")
      ->check(FiniteNonNegative());
  sub->add_option("--tick-frames", args->tick_frames,
                  "A tick every N frames on the per-marker paths (default: about 150 ticks)")
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--ghost-interval", args->ghost_interval_s,
                  "Seconds between ghosts (default 0.25; they fade over 2 s)")
      ->check(FinitePositive());
  sub->add_option("--width", args->width_px, "Width of every picture in pixels (default 960)")
      ->check(CLI::Range(320, 4000));
  sub->add_option("--rotation", args->rotations,
                  "A BVH joint whose rotation path is drawn on its sphere (repeatable)");
  sub->add_option("--first", args->first, "With --edits: apply only the first N edits")
      ->check(CLI::NonNegativeNumber);
  AddReadOptions(sub, &args->read_flags);
  return [args] { return RunGuarded("mocap plot", args->input, [&] { return RunPlot(*args); }); };
}

}  // namespace mocap::tool
