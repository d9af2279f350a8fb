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
#include "edit_list_job.h"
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
  int first = -1;         // apply only the first N edits (-1: all)
  bool from_fit = false;  // --from-fit: the edited fit everywhere (capture_detail.h)
};

// The exit code of a run that stops at a step; empty: go on.
using Stop = std::optional<int>;

// What the steps of a run hand on.
struct EditRun {
  OutputFiles files;  // every output, staged: nothing is written unless the whole run succeeds
  std::vector<Edit> edits;
  TakeRead read;  // the input take
  FitOptions fit_options;
  EditListNames names;
  EditListOutcome outcome;  // the fit, the edits, the output take (edit_list_job.h)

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

// The edited take and the report, staged.
Stop StageOutputs(const EditArgs& args, EditRun* run) {
  const Take& out = run->outcome.take;
  std::vector<std::string> warnings;
  Result<std::string> bytes = FormatTake(out, args.output, &warnings);
  for (const std::string& w : warnings)
    fmt::print(stderr, "mocap edit: warning: {}: {}\n", args.output, w);
  if (Status s = bytes.ok() ? run->files.Stage(args.output, *bytes) : bytes.status(); !s.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", s.ToString());
    return 1;
  }
  if (args.report.empty()) return std::nullopt;
  const Json report = EditReportJson(run->take(), run->edits, run->outcome, run->names,
                                     run->read.warnings, FormatForPath(args.output));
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
Stop StagePlots(const EditArgs& args, EditRun* run, std::string* page) {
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
  request.fitted = &run->outcome.fitted;
  request.edited = &run->outcome.edited;
  request.edited_bvh = run->outcome.from_skeleton ? &run->outcome.take : nullptr;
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
  args.fit.ApplyTo(&run.fit_options);
  run.names = {args.input, args.edits, args.output};
  Result<EditListOutcome> outcome =
      RunEditList(run.take(), run.edits, run.fit_options, FormatForPath(args.output), run.names,
                  EditListOptions{args.from_fit});
  if (!outcome.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", outcome.status().message());
    return 1;
  }
  run.outcome = std::move(outcome).value();
  for (const std::string& w : EditListWarnings(run.outcome))
    fmt::print(stderr, "mocap edit: warning: {}\n", w);
  const Take& take = run.take();
  const int64_t count = run.outcome.frame_count;
  const std::string others = NonMarkerCountsText(take);
  if (!others.empty() && count != take.FrameCount()) {
    fmt::print(stderr,
               "mocap edit: warning: the edits changed the duration ({} -> {} frames); the points "
               "that are not markers ({}) are kept as read, {} to the new length\n",
               take.FrameCount(), count, others,
               count > take.FrameCount() ? "padded with gaps" : "cut");
  }
  if (Stop stop = StageOutputs(args, &run)) return *stop;
  std::string plots_page;
  if (!args.plots.empty()) {
    if (Stop stop = StagePlots(args, &run, &plots_page)) return *stop;
  }
  if (Status s = run.files.Commit(); !s.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", s.ToString());
    return 1;
  }
  fmt::print(stderr, "mocap edit: {} + {} ({} edits) -> {}: {} markers, {} frames\n", args.input,
             args.edits, run.edits.size(), args.output, run.outcome.edited.size(), count);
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
  sub->add_flag("--from-fit", args->from_fit,
                "Write the edited fit at every frame (smooth), not the capture kept outside the "
                "edits with its detail carried through them");
  AddReadOptions(sub, &args->read_flags);
  return [args] { return RunGuarded("mocap edit", args->input, [&] { return RunEdit(*args); }); };
}

}  // namespace mocap::tool
