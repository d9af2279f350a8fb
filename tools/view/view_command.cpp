// `mocap view`'s run (view_command.h): the steps from the parsed command line to the files
// written at the end. Part of the drawing plugin, which the program loads for this command.
#include "view_command.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bvh_edit.h"
#include "controller.h"
#include "edit_job.h"
#include "edit_json.h"
#include "edited_output.h"
#include "flag_values.h"
#include "json_text.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/output_files.h"
#include "mocap/io/take_file.h"
#include "output_plan.h"
#include "point_kinds.h"
#include "renderer.h"
#include "state_json.h"
#include "window.h"

namespace mocap::tool {
namespace {

using Stop = std::optional<int>;

// What the steps share.
struct ViewRun {
  std::vector<Edit> edits;
  std::vector<view::InputEvent> events;
  TakeRead read;
  view::ViewerState state;
};

int Fail(const Status& s) {
  fmt::print(stderr, "mocap view: {}\n", s.ToString());
  return 1;
}

// Every path checked first (no output may be an input), the edit list and the script read.
Stop ReadInputs(const ViewArgs& args, ViewRun* run) {
  OutputFiles files;
  if (Status s = PlanOutputs(&files,
                             {{args.input, "the input take"},
                              {args.edits, "the edit list"},
                              {args.script, "the event script"}},
                             {{args.output, "-o"},
                              {args.save_edits, "--save-edits"},
                              {args.screenshot, "--screenshot"},
                              {args.state_json, "--state-json"}});
      !s.ok()) {
    fmt::print(stderr, "mocap view: {}\n", s.message());
    return RefusalExitCode(s);
  }
  if (!args.edits.empty()) {
    Result<std::vector<Edit>> edits = ReadEdits(args.edits);
    if (!edits.ok()) return Fail(edits.status());
    run->edits = std::move(edits).value();
  }
  if (!args.script.empty()) {
    Result<std::vector<view::InputEvent>> events = view::ReadEventScript(args.script);
    if (!events.ok()) return Fail(events.status());
    run->events = std::move(events).value();
  }
  Result<TakeRead> read = ReadTake(args.input, ReadOptionsFromFlags(args.read_flags));
  if (!read.ok()) return Fail(read.status());
  run->read = std::move(read).value();
  for (const std::string& w : run->read.warnings)
    fmt::print(stderr, "mocap view: warning: {}\n", w);
  if (Status s = CheckEditsNameMarkers(run->edits, run->read.take, args.edits); !s.ok()) {
    fmt::print(stderr, "mocap view: {}\n", s.message());
    return 1;
  }
  return std::nullopt;
}

// The take fitted as `mocap edit` fits it and the edit list applied: the document.
Stop OpenDocument(const ViewArgs& args, ViewRun* run) {
  FitOptions fit_options;
  args.fit.ApplyTo(&fit_options);
  std::vector<std::string> warnings;
  Result<std::vector<MarkerMotions>> fitted =
      FitTakeForEdits(run->read.take, fit_options, args.input, &warnings);
  if (!fitted.ok()) return Fail(fitted.status());
  for (const std::string& w : warnings) fmt::print(stderr, "mocap view: warning: {}\n", w);
  // The fit's findings (gaps bridged and not, spikes removed), of the motions as fitted.
  std::vector<view::MarkerFindings> findings =
      view::FindFitFindings(run->read.take, *fitted, fit_options);
  Result<view::Document> doc =
      view::Document::Open(run->read.take, std::move(fitted).value(), run->edits, args.edits);
  if (!doc.ok()) {
    fmt::print(stderr, "mocap view: {}\n", doc.status().message());
    return 1;
  }
  run->state.document = std::move(doc).value();
  run->state.SetFindings(std::move(findings));
  return std::nullopt;
}

// The selection from --marker: each a marker of the take.
Stop SelectMarkers(const ViewArgs& args, view::ViewerState* state) {
  const std::vector<MarkerMotions>& markers = state->document.markers();
  for (const std::string& name : args.markers) {
    if (const Track* other = NonMarkerNamed(state->document.take(), name)) {
      fmt::print(stderr, "mocap view: {}: --marker: {}\n", args.input,
                 NotAMarker(*other, "the viewer edits markers"));
      return 1;
    }
    size_t k = 0;
    while (k < markers.size() && markers[k].name != name) ++k;
    if (k == markers.size()) {
      fmt::print(stderr, "mocap view: {}: no marker named '{}'\n", args.input, name);
      return 1;
    }
    if (!state->IsSelected(k)) state->selection.push_back(k);
  }
  return std::nullopt;
}

// The viewer's settings from the flags: size, up axis, view, time, selection, camera.
Stop SetUpState(const ViewArgs& args, ViewRun* run) {
  view::ViewerState& s = run->state;
  s.options.width_px = args.width_px;
  s.options.height_px = args.height_px;
  Result<plot::ViewKind> kind = plot::ParseViewKind(args.view);
  if (!kind.ok()) {
    fmt::print(stderr, "mocap view: --view: {}\n", kind.status().message());
    return 2;
  }
  const Take& take = s.document.take();
  s.camera.up = args.up.empty() ? (take.bvh ? view::UpAxis::kY : view::UpAxis::kZ)
                                : (args.up == "y" ? view::UpAxis::kY : view::UpAxis::kZ);
  s.view_kind = *kind;
  s.camera.SetView(*kind);
  const double t = args.time_s.value_or(take.StartTime());
  // Within half a frame of the take: --time is rounded to the nearest frame.
  const double half_frame = 0.5 / take.frame_rate_hz;
  if (take.FrameCount() == 0) {
    fmt::print(stderr, "mocap view: the take has no frames: nothing to show\n");
    return 1;
  }
  if (!(t >= take.StartTime() - half_frame && t <= take.EndTime() + half_frame)) {
    fmt::print(stderr, "mocap view: --time {}: the take runs from {} s to {} s\n", t,
               take.StartTime(), take.EndTime());
    return 2;
  }
  s.time_s = s.TimeOfFrame(
      std::clamp<int64_t>(std::llround(t * take.frame_rate_hz), s.FirstFrame(), s.LastFrame()));
  if (Stop stop = SelectMarkers(args, &s)) return stop;
  view::FrameSelection(&s);  // everything when nothing is selected
  return std::nullopt;
}

Status WriteEditList(const std::string& path, const view::ViewerState& s) {
  return WriteFileAtomically(path, EditListText(s.document.AppliedEdits()));
}

// The edited take's bytes for -o, or why not (nothing is written then).
Result<std::string> EditedTakeBytes(const ViewArgs& args, const view::ViewerState& s) {
  std::vector<std::string> warnings;
  Result<Take> edited = view::EditedOutputTake(s.document, args.output, &warnings);
  for (const std::string& w : warnings) fmt::print(stderr, "mocap view: warning: {}\n", w);
  if (!edited.ok()) {
    return Status(edited.status().code(),
                  args.output + ": " + edited.status().message() +
                      (args.save_edits.empty()
                           ? " (nothing written; the edits are not saved: give --save-edits to "
                             "keep them)"
                           : " (nothing written but the edit list, in " + args.save_edits + ")"));
  }
  std::vector<std::string> format_warnings;
  Result<std::string> bytes = FormatTake(*edited, args.output, &format_warnings);
  for (const std::string& w : format_warnings)
    fmt::print(stderr, "mocap view: warning: {}: {}\n", args.output, w);
  return bytes;
}

// The outputs at the end: the edit list first (the work of the session, saved whatever
// follows), then the last frame, the state and the edited take, each made in memory and
// staged, and put in place together only when all are ready: a failure writes none of them.
Stop WriteOutputs(const ViewArgs& args, const view::ViewerState& s) {
  if (!args.save_edits.empty()) {
    if (Status st = WriteEditList(args.save_edits, s); !st.ok()) return Fail(st);
  }
  OutputFiles files;
  const auto stage = [&files](const std::string& path, const char* role, const std::string& bytes) {
    Status st = files.AddOutput(path, role);
    return st.ok() ? files.Stage(path, bytes) : st;
  };
  Result<view::RenderedFrame> frame = view::RenderFrame(s);
  if (!frame.ok()) return Fail(frame.status());
  if (!args.screenshot.empty()) {
    std::vector<uchar> png;
    if (!cv::imencode(".png", frame->image, png))
      return Fail(Status(ErrorCode::kIoError, args.screenshot + ": the PNG could not be encoded"));
    if (Status st = stage(args.screenshot, "--screenshot", std::string(png.begin(), png.end()));
        !st.ok())
      return Fail(st);
  }
  if (!args.state_json.empty()) {
    if (Status st =
            stage(args.state_json, "--state-json", DumpJson(view::StateJson(s, *frame), 1) + "\n");
        !st.ok())
      return Fail(st);
  }
  if (!args.output.empty()) {
    Result<std::string> bytes = EditedTakeBytes(args, s);
    if (!bytes.ok()) return Fail(bytes.status());
    if (Status st = stage(args.output, "-o", *bytes); !st.ok()) return Fail(st);
  }
  if (Status st = files.Commit(); !st.ok()) return Fail(st);
  return std::nullopt;
}

// The frame's size, before any work.
Stop CheckSize(const ViewArgs& args) {
  view::ViewerOptions options;
  options.width_px = args.width_px;
  options.height_px = args.height_px;
  if (Status s = options.Validate(); !s.ok()) {
    fmt::print(stderr, "mocap view: --width/--height: {}\n", s.message());
    return 2;
  }
  return std::nullopt;
}

}  // namespace

// Whether a window is to open (no --script, DISPLAY set), and then that it can, before any
// work: Qt would abort the process later, with nothing written.
Stop CheckWindow(const ViewArgs& args, bool* headless) {
  const char* display = std::getenv("DISPLAY");
  *headless = !args.script.empty() || display == nullptr || *display == '\0';
  if (*headless) return std::nullopt;
  if (Status s = view::CheckDisplay(); !s.ok()) {
    fmt::print(stderr, "mocap view: {}\n", s.message());
    return 1;
  }
  return std::nullopt;
}

int RunView(const ViewArgs& args) {
  ViewRun run;
  bool headless = true;
  if (Stop stop = CheckSize(args)) return *stop;
  if (Stop stop = ReadInputs(args, &run)) return *stop;
  if (Stop stop = CheckWindow(args, &headless)) return *stop;
  if (Stop stop = OpenDocument(args, &run)) return *stop;
  if (Stop stop = SetUpState(args, &run)) return *stop;
  view::Controller::Save save;
  if (!args.save_edits.empty())
    save = [path = args.save_edits](const view::ViewerState& s) { return WriteEditList(path, s); };
  view::Controller controller(&run.state, save);
  if (headless) {
    if (args.script.empty())
      fmt::print(stderr, "mocap view: no display (DISPLAY is not set): no window, no events\n");
    view::ReplayEvents(run.events, &controller);
  } else if (Status s = view::RunWindow("mocap view: " + args.input, &run.state, &controller);
             !s.ok()) {
    return Fail(s);
  }
  controller.CancelDrag();  // a drag still held at the end is not committed
  if (Stop stop = WriteOutputs(args, run.state)) return *stop;
  fmt::print(stderr, "mocap view: {}: {} markers, {} edits ({} applied), frame {}\n", args.input,
             run.state.document.markers().size(), run.state.document.edit_count(),
             run.state.document.applied_count(), run.state.Frame());
  return 0;
}

}  // namespace mocap::tool
