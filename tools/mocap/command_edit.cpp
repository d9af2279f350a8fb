// mocap edit IN --edits EDITS.json -o OUT [--report R.json] [--tolerance-mm X] [--max-gap-s S]
// Fits every marker, applies the edit list in order (schema in docs/edit-list.md) and writes
// every marker's edited motion resampled at the input's frames (over the new duration after
// a change of duration). Rows that no piece of a marker covers are gaps: a timing edit
// warps every piece of every marker it names, so those gaps sit at the warped times. A
// marker that has no fitted motion at all is written as gaps, with a warning. An empty
// list gives the fitted take.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bvh_edit.h"
#include "commands.h"
#include "edit_job.h"
#include "edit_json.h"
#include "fit_flags.h"
#include "json_text.h"
#include "mocap/document/remove_samples.h"
#include "mocap/edit/clock_map.h"
#include "mocap/edit/edit_list.h"
#include "mocap/fit/fit.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/output_files.h"
#include "mocap/io/take_file.h"
#include "mocap/take/limits.h"
#include "output_plan.h"
#include "plots.h"
#include "point_kinds.h"
#include "read_options.h"
#include "run_guard.h"

namespace mocap::tool {
namespace {

using Json = nlohmann::json;

struct EditArgs {
  ReadFlags read_flags;  // --units, --bvh-unit-mm
  std::string input, edits, output, report, plots;
  FitFlags fit;
  int first = -1;  // apply only the first N edits (-1: all)
};

// The exit code of a run that stops at a step; empty: go on.
using Stop = std::optional<int>;

// What the steps of a run hand on.
struct EditRun {
  OutputFiles files;  // every output, staged: nothing is written unless the whole run succeeds
  std::vector<Edit> edits;
  TakeRead read;  // the input take
  FitOptions fit_options;
  std::vector<MarkerMotions> markers;  // fitted, then edited; markers[k]: the k-th marker track
  std::vector<std::string> take_warnings;
  Json report_edits = Json::array();
  double duration_change = 0.0;  // the take's end moves as the edits' ranges end later
  BvhEditTrail trail;            // for a BVH output: the timing edits' clock, the root's moves

  const Take& take() const { return read.take; }
};

// The outputs planned, the edit list read (cut to --first) and the take read, the edits'
// markers checked against it.
Stop ReadInputs(const EditArgs& args, EditRun* run) {
  // Every path checked before any work: nothing is written over an input, and nothing at all
  // unless the whole run succeeds.
  if (Status s =
          PlanOutputs(&run->files, {{args.input, "the input take"}, {args.edits, "the edit list"}},
                      {{args.output, "-o"}, {args.report, "--report"}}, {{args.plots, "--plots"}});
      !s.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", s.message());
    return RefusalExitCode(s);
  }
  if (!args.plots.empty()) {
    if (Status s = DrawingAvailable(); !s.ok()) {
      fmt::print(stderr, "mocap edit: --plots: {}\n", s.message());
      return 1;
    }
  }
  Result<std::vector<Edit>> edits = ReadEdits(args.edits);
  if (!edits.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", edits.status().ToString());
    return 1;
  }
  if (args.first >= 0) {
    if (static_cast<size_t>(args.first) > edits->size()) {
      fmt::print(stderr, "mocap edit: --first {}: {} holds only {} edits\n", args.first, args.edits,
                 edits->size());
      return 2;
    }
    edits->resize(static_cast<size_t>(args.first));  // the later ones undone
  }
  run->edits = std::move(edits).value();
  Result<TakeRead> read = ReadTake(args.input, ReadOptionsFromFlags(args.read_flags));
  if (!read.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", read.status().ToString());
    return 1;
  }
  run->read = std::move(read).value();
  for (const std::string& w : run->read.warnings)
    fmt::print(stderr, "mocap edit: warning: {}\n", w);
  if (Status s = CheckEditsNameMarkers(run->edits, run->take(), args.edits); !s.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", s.message());
    return 1;
  }
  return std::nullopt;
}

// Every marker fitted, with a warning for each one that has samples but no motion.
Stop FitMarkers(const EditArgs& args, EditRun* run) {
  args.fit.ApplyTo(&run->fit_options);
  Result<std::vector<MarkerMotions>> fitted =
      FitTakeForEdits(run->take(), run->fit_options, args.input, &run->take_warnings);
  if (!fitted.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", fitted.status().ToString());
    return 1;
  }
  run->markers = std::move(fitted).value();
  for (const std::string& w : run->take_warnings)
    fmt::print(stderr, "mocap edit: warning: {}\n", w);
  return std::nullopt;
}

// The edits applied in order, each one's warnings printed and kept for the report.
Stop ApplyEditList(const EditArgs& args, EditRun* run) {
  for (size_t i = 0; i < run->edits.size(); ++i) {
    const Edit& e = run->edits[i];
    std::vector<std::string> warnings;
    double change = 0.0;
    std::vector<RemovedSamples> removed;
    if (Status s = ApplyEditForBvh(e, run->take(), &run->markers, &warnings, &run->trail, &change,
                                   &removed);
        !s.ok()) {
      fmt::print(stderr, "mocap edit: {}: edit {} ({}): {}\n", args.edits, i, EditOpName(e.op),
                 s.message());
      return 1;
    }
    run->duration_change += change;
    for (const std::string& w : warnings)
      fmt::print(stderr, "mocap edit: warning: edit {}: {}\n", i, w);
    run->report_edits.push_back({{"index", i},
                                 {"op", EditOpName(e.op)},
                                 {"markers", e.markers.empty() ? Json("all") : Json(e.markers)},
                                 {"warnings", warnings}});
    if (e.op == EditOp::kRemoveSamples) {
      Json& entry = run->report_edits.back();
      entry["frames"] = {e.frame_first, e.frame_last};
      entry["removed"] = Json::array();
      for (const RemovedSamples& r : removed) {
        entry["removed"].push_back(
            {{"marker", r.marker}, {"frames_removed", r.removed}, {"filled_by", r.filled_by}});
      }
    }
  }
  return std::nullopt;
}

// The output frames: the input's grid, over the edited duration.
Stop CountOutputFrames(const EditArgs& args, const EditRun& run, int64_t* count) {
  Result<int64_t> frames = EditedFrameCount(run.take(), run.markers, run.duration_change);
  if (!frames.ok()) {
    fmt::print(stderr, "mocap edit: {}: {}\n", args.edits, frames.status().message());
    return 1;
  }
  *count = *frames;
  return std::nullopt;
}

// The take a BVH output gets: every channel retimed by the timing edits' clock, the
// skeleton moved by its root's spatial edits; edits that would move other joints refused.
Stop EditedBvh(const EditArgs& args, EditRun* run_out, const std::vector<MarkerMotions>& before,
               int64_t count, Take* out) {
  const EditRun& run = *run_out;
  if (Status s = CheckEditsWritableAsBvh(run.edits, run.trail.applied, run.take()); !s.ok()) {
    fmt::print(stderr, "mocap edit: {}: {} (nothing written)\n", args.edits, s.message());
    return 1;
  }
  std::vector<std::string> warnings;
  std::vector<SkeletonEditDone> done;
  Result<Take> take = EditedBvhOutput(run.edits, run.trail, run.take(), before, run.markers, count,
                                      &warnings, &done);
  for (const std::string& w : warnings) {
    fmt::print(stderr, "mocap edit: warning: {}\n", w);
    run_out->take_warnings.push_back(w);  // and in the report's warnings
  }
  if (!take.ok()) {
    fmt::print(stderr, "mocap edit: {}: {}\n", args.output, take.status().message());
    return 1;
  }
  // Per skeleton edit: what the IK (or the turn) did.
  for (const SkeletonEditDone& d : done) {
    const SkeletonEditReport& r = d.report;
    Json entry = {{"joint", r.joint},
                  {"frames_solved", r.frames_solved},
                  {"max_rotation_change_deg", r.max_rotation_change_deg}};
    if (!r.chain.empty()) {
      entry["chain"] = r.chain;
      entry["worst_goal_miss_mm"] = r.worst_goal_miss_mm;
      entry["goal_miss_at_time_mm"] = r.goal_miss_at_time_mm;
    }
    Json& edit = run_out->report_edits[d.edit_index];
    edit[r.chain.empty() ? "rotate" : "ik"] = entry;
    for (const std::string& w : r.warnings) {  // the edit's own, as ApplyEditList prints them
      fmt::print(stderr, "mocap edit: warning: edit {}: {}\n", d.edit_index, w);
      edit["warnings"].push_back(w);
    }
  }
  *out = std::move(take).value();
  return std::nullopt;
}

// The edited take and the report, staged.
Stop StageOutputs(const EditArgs& args, EditRun* run, const Take& out, int64_t count) {
  std::vector<std::string> warnings;
  Result<std::string> bytes = FormatTake(out, args.output, &warnings);
  for (const std::string& w : warnings)
    fmt::print(stderr, "mocap edit: warning: {}: {}\n", args.output, w);
  if (Status s = bytes.ok() ? run->files.Stage(args.output, *bytes) : bytes.status(); !s.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", s.ToString());
    return 1;
  }
  if (args.report.empty()) return std::nullopt;
  const Take& take = run->take();
  Json report = {{"input", args.input},
                 {"edits_file", args.edits},
                 {"output", args.output},
                 {"frame_count", count},
                 {"duration_s", static_cast<double>(count - 1) / take.frame_rate_hz},
                 {"warnings", run->take_warnings},
                 {"file_warnings", run->read.warnings},  // the reader's, as clean's report
                 {"edits", run->report_edits},
                 {"non_marker_points", NonMarkerPointsJson(take)}};
  if (out.bvh && FormatForPath(args.output) == TakeFormat::kBvh) {
    // Which input frame each output frame shows (fractional between two): the edits' clock.
    const Eigen::VectorXd source = BvhSourceFrames(take, run->trail.clock, count);
    report["bvh_source_frames"] = std::vector<double>(source.data(), source.data() + source.size());
  }
  if (Status s = run->files.Stage(args.report, DumpJson(report, 1) + "\n"); !s.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", s.ToString());
    return 1;
  }
  return std::nullopt;
}

// The pictures: the fitted motions before, the edited ones after, the last edit marked;
// the gap map and residuals from the take's cleanup; `edited_bvh` (when the output is
// written from the skeleton) drawn over the input's skeleton. `page`: where the HTML page
// goes.
Stop StagePlots(const EditArgs& args, EditRun* run, const std::vector<MarkerMotions>& before,
                const Take* edited_bvh, std::string* page) {
  const Take& take = run->take();
  Result<CleanResult> clean = CleanTake(take);
  if (!clean.ok()) {
    fmt::print(stderr, "mocap edit: {}: {}\n", args.input, clean.status().message());
    return 1;
  }
  PlotRequest request;
  request.dir = args.plots;
  request.stem = std::filesystem::path(args.output).stem().string();
  request.title = std::filesystem::path(args.input).filename().string() + " + " +
                  std::filesystem::path(args.edits).filename().string();
  request.input = &take;
  request.clean = &*clean;
  request.fitted = &before;
  request.edited = &run->markers;
  request.edited_bvh = edited_bvh;
  request.outputs = &run->files;
  MarkLastEdit(run->edits, run->take(), &request);
  Result<PlotSet> set = WritePlots(request);
  if (!set.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", set.status().ToString());
    return 1;
  }
  *page = args.plots + "/" + set->html;
  return std::nullopt;
}

int RunEdit(const EditArgs& args) {
  EditRun run;
  if (Stop stop = ReadInputs(args, &run)) return *stop;
  if (Stop stop = FitMarkers(args, &run)) return *stop;
  // A BVH output is written from the skeleton: it needs the fitted root to tell its moves.
  // So is any output of a BVH take with skeleton edits (IK, rotate): its joints' positions
  // are the FK of the edited rotations, bones rigid.
  const bool bvh_in = run.take().bvh.has_value();
  const std::vector<MarkerMotions> before =
      args.plots.empty() && !bvh_in ? std::vector<MarkerMotions>{} : run.markers;
  if (Stop stop = ApplyEditList(args, &run)) return *stop;
  const bool bvh_out =
      bvh_in && (FormatForPath(args.output) == TakeFormat::kBvh || run.trail.HasSkeletonEdits());
  int64_t count = 0;
  if (Stop stop = CountOutputFrames(args, run, &count)) return *stop;
  const Take& take = run.take();
  const std::string others = NonMarkerCountsText(take);
  if (!others.empty() && count != take.FrameCount()) {
    fmt::print(stderr,
               "mocap edit: warning: the edits changed the duration ({} -> {} frames); the points "
               "that are not "
               "markers ({}) are kept as read, {} to the new length\n",
               take.FrameCount(), count, others,
               count > take.FrameCount() ? "padded with gaps" : "cut");
  }
  Take out;
  if (bvh_out) {
    if (Stop stop = EditedBvh(args, &run, before, count, &out)) return *stop;
  } else {
    std::vector<std::string> take_warnings;
    out = EditedTake(take, run.markers, count, &take_warnings);
    for (const std::string& w : take_warnings) fmt::print(stderr, "mocap edit: warning: {}\n", w);
  }
  if (Stop stop = StageOutputs(args, &run, out, count)) return *stop;
  std::string plots_page;
  if (!args.plots.empty()) {
    if (Stop stop = StagePlots(args, &run, before, bvh_out ? &out : nullptr, &plots_page))
      return *stop;
  }
  if (Status s = run.files.Commit(); !s.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", s.ToString());
    return 1;
  }
  fmt::print(stderr, "mocap edit: {} + {} ({} edits) -> {}: {} markers, {} frames\n", args.input,
             args.edits, run.edits.size(), args.output, run.markers.size(), count);
  if (!others.empty())
    fmt::print(stderr, "mocap edit: not edited, not markers: {} (written as read)\n", others);
  if (!plots_page.empty()) fmt::print(stderr, "mocap edit: pictures in {}\n", plots_page);
  return 0;
}

}  // namespace

Command AddEdit(CLI::App& app) {
  auto args = std::make_shared<EditArgs>();
  CLI::App* sub = app.add_subcommand(
      "edit", "Apply an edit list (JSON, see docs/edit-list.md) to the fitted markers of a take");
  sub->add_option("input", args->input, "Input take")->required();
  sub->add_option("--edits", args->edits, "The edit list (JSON)")->required();
  sub->add_option("-o,--output", args->output, "The edited take (format from the extension)")
      ->required();
  sub->add_option("--report", args->report, "What was done, as JSON");
  AddFitFlags(sub, &args->fit,
              {"Fit tolerance (default: from the noise)",
               "Bridge gaps up to this long when fitting (default 0.5 s)"});
  sub->add_option(
      "--plots", args->plots,
      "Draw the pictures (before and after the edits) and an HTML page into this folder");
  sub->add_option(
         "--first", args->first,
         "Apply only the first N edits of the list (undo the later ones; the file is not changed)")
      ->check(CLI::NonNegativeNumber);
  AddReadOptions(sub, &args->read_flags);
  return [args] { return RunGuarded("mocap edit", args->input, [&] { return RunEdit(*args); }); };
}

}  // namespace mocap::tool
