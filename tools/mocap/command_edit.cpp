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

#include "commands.h"
#include "edit_json.h"
#include "fit_flags.h"
#include "json_text.h"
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
  std::string units;  // --units: a CSV input's units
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
  Result<TakeRead> read = ReadTake(args.input, ReadOptionsFromFlags(args.units));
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
  const Take& take = run->take();
  args.fit.ApplyTo(&run->fit_options);
  Result<std::vector<MarkerMotions>> fitted = FitMarkerMotions(take, run->fit_options, args.input);
  if (!fitted.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", fitted.status().ToString());
    return 1;
  }
  run->markers = std::move(fitted).value();
  const std::vector<MarkerMotions>& markers = run->markers;
  // A marker whose samples make no motion (no two of them close enough to bridge) has
  // nothing an edit could move or retime: it is written as gaps, as the fitted take has it.
  // markers[k] is the k-th marker track (the points that are not markers are not fitted).
  std::vector<size_t> marker_tracks;
  for (size_t t = 0; t < take.tracks.size(); ++t) {
    if (take.tracks[t].IsMarker()) marker_tracks.push_back(t);
  }
  for (size_t k = 0; k < markers.size(); ++k) {
    const int64_t valid = take.tracks[marker_tracks[k]].ValidCount();
    if (markers[k].pieces.empty() && valid > 0) {
      run->take_warnings.push_back(fmt::format(
          "marker '{}' has no fitted motion ({} valid sample{}, but no two kept ones within "
          "--max-gap-s {} s of each other): it is written as gaps, whatever the edits",
          markers[k].name, valid, valid == 1 ? "" : "s", run->fit_options.max_gap_s));
    }
  }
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
    if (Status s = ApplyEdit(e, run->take().frame_rate_hz, &run->markers, &warnings, &change);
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
  }
  return std::nullopt;
}

// The output frames: the input's grid, over the edited duration (the end moved by the
// edits, or further if some marker's motion now ends later still).
Stop CountOutputFrames(const EditArgs& args, const EditRun& run, int64_t* count) {
  const Take& take = run.take();
  double end = take.EndTime() + run.duration_change;
  for (const MarkerMotions& m : run.markers) {
    for (const Motion& p : m.pieces) end = std::max(end, p.EndTime());
  }
  const double frames_needed = std::floor((end - take.StartTime()) * take.frame_rate_hz + 1e-6) + 1;
  if (Status s = CheckTakeSize(frames_needed, static_cast<double>(take.tracks.size()),
                               "after the edits the take");
      !s.ok()) {
    fmt::print(stderr, "mocap edit: {}: {}\n", args.edits, s.message());
    return 1;
  }
  *count = static_cast<int64_t>(frames_needed);
  return std::nullopt;
}

// The markers' edited motions in their tracks (markers[j] is the j-th marker track); the
// other points as read, cut or padded with gaps when the edits changed the duration.
void PlaceTracks(const EditRun& run, int64_t count, Take* out) {
  const Take& take = run.take();
  const FrameTimes frames{take.StartTime(), take.frame_rate_hz, count};
  size_t next_marker = 0;
  for (Track& track : out->tracks) {
    if (!track.IsMarker()) {
      const int64_t had = track.FrameCount();
      if (count != had) {
        Eigen::MatrixX3d values = Eigen::MatrixX3d::Constant(count, 3, std::nan(""));
        const int64_t keep = std::min(had, count);
        values.topRows(keep) = track.positions_mm.topRows(keep);
        track.positions_mm = std::move(values);
        if (track.residuals.size() == had) {
          Eigen::VectorXd residuals = Eigen::VectorXd::Constant(count, -1.0);
          residuals.head(keep) = track.residuals.head(keep);
          track.residuals = std::move(residuals);
        }
      }
      continue;
    }
    std::vector<const Motion*> pieces;
    for (const Motion& p : run.markers[next_marker++].pieces) pieces.push_back(&p);
    track.positions_mm = ResamplePieces(pieces, frames);
    track.residuals = Eigen::VectorXd::Zero(count);
    for (int64_t i = 0; i < count; ++i) {
      if (!track.positions_mm.row(i).allFinite()) track.residuals[i] = -1.0;
    }
  }
}

// A C3D take's camera masks at the new frame count (the points that are not markers keep
// theirs), and its analog channels left out when the duration changed.
void FitC3dRecord(const Take& take, int64_t count, Take* out) {
  const auto& masks = take.c3d->camera_masks;
  const bool have = masks.rows() == take.FrameCount() &&
                    masks.cols() == static_cast<Eigen::Index>(take.tracks.size());
  out->c3d->camera_masks.setZero(count, static_cast<Eigen::Index>(out->tracks.size()));
  const int64_t keep = std::min(count, take.FrameCount());
  for (size_t k = 0; k < take.tracks.size() && have; ++k) {
    const Eigen::Index c = static_cast<Eigen::Index>(k);
    if (!take.tracks[k].IsMarker())
      out->c3d->camera_masks.col(c).head(keep) = masks.col(c).head(keep);
  }
  if (count != take.FrameCount() && out->c3d->analog.size() > 0) {
    fmt::print(stderr,
               "mocap edit: warning: the edits changed the duration ({} -> {} frames); the "
               "analog channels are left out\n",
               take.FrameCount(), count);
    out->c3d->analog.resize(0, 0);
    out->c3d->analog_samples_per_frame = 0;
  }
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
  const Json report = {{"input", args.input},
                       {"edits_file", args.edits},
                       {"output", args.output},
                       {"frame_count", count},
                       {"duration_s", static_cast<double>(count - 1) / take.frame_rate_hz},
                       {"warnings", run->take_warnings},
                       {"edits", run->report_edits},
                       {"non_marker_points", NonMarkerPointsJson(take)}};
  if (Status s = run->files.Stage(args.report, DumpJson(report, 1) + "\n"); !s.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", s.ToString());
    return 1;
  }
  return std::nullopt;
}

// The pictures: the fitted motions before, the edited ones after, the last edit marked;
// the gap map and residuals from the take's cleanup. `page`: where the HTML page goes.
Stop StagePlots(const EditArgs& args, EditRun* run, const std::vector<MarkerMotions>& before,
                std::string* page) {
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
  request.outputs = &run->files;
  MarkLastEdit(run->edits, &request);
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
  const std::vector<MarkerMotions> before =
      args.plots.empty() ? std::vector<MarkerMotions>{} : run.markers;
  if (Stop stop = ApplyEditList(args, &run)) return *stop;
  int64_t count = 0;
  if (Stop stop = CountOutputFrames(args, run, &count)) return *stop;
  const Take& take = run.take();
  Take out = take;
  PlaceTracks(run, count, &out);
  const std::string others = NonMarkerCountsText(take);
  if (!others.empty() && count != take.FrameCount()) {
    fmt::print(stderr,
               "mocap edit: warning: the edits changed the duration ({} -> {} frames); the points "
               "that are not "
               "markers ({}) are kept as read, {} to the new length\n",
               take.FrameCount(), count, others,
               count > take.FrameCount() ? "padded with gaps" : "cut");
  }
  if (out.c3d) FitC3dRecord(take, count, &out);
  if (Stop stop = StageOutputs(args, &run, out, count)) return *stop;
  std::string plots_page;
  if (!args.plots.empty()) {
    if (Stop stop = StagePlots(args, &run, before, &plots_page)) return *stop;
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
  AddReadOptions(sub, &args->units);
  return [args] { return RunGuarded("mocap edit", args->input, [&] { return RunEdit(*args); }); };
}

}  // namespace mocap::tool
