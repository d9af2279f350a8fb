// Any text as a `mocap view --script` event script, parsed and then driven through the
// viewer's headless controller (tools/view/controller.h, the handler the window calls) on a
// small generated take: drags of every tool (the paper's temporal, spatial, velocity and
// time scale drags, range bars, ticks, the timeline), undo and redo, sample removal, keys,
// saves; then what `mocap view` writes at the end: the edit list, the frame, and the edited
// take (`-o`, through `mocap edit`'s functions). Never a crash, whatever the events; and no
// lost work: the saved edit list reads back, and reopens on the take as the same list.
//
// A script holding the comment `#bvh` drives a small BVH skeleton instead of the markers
// (the IK and retiming of the BVH output). On start the fuzzer writes seed scripts
// (seed-*.txt, only when missing) into its corpus folder: drags from each marker's screen
// position with each modifier, since random pixels seldom land on a marker.
#include <fmt/core.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "controller.h"
#include "edit_job.h"
#include "edit_json.h"
#include "edited_output.h"
#include "events.h"
#include "mocap/io/bvh.h"
#include "mocap/io/take_file.h"
#include "renderer.h"
#include "viewer_state.h"

namespace {

using namespace mocap;

constexpr size_t kMaxEvents = 400;  // per input: bounds a run's time
constexpr double kRate = 60.0;
constexpr int kFrames = 150;

// Three markers on smooth loops (one with a gap), a little pseudo-random noise.
Take MarkerTake() {
  Take take;
  take.frame_rate_hz = kRate;
  take.source_format = "csv";
  uint32_t seed = 12345;
  const auto noise = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return (static_cast<double>(seed >> 8) / (1u << 24) - 0.5) * 0.6;
  };
  for (int m = 0; m < 3; ++m) {
    Track t;
    t.name = std::string("M") + static_cast<char>('A' + m);
    t.positions_mm.resize(kFrames, 3);
    for (int i = 0; i < kFrames; ++i) {
      const double s = i / kRate;
      t.positions_mm.row(i) << 300 * std::cos(2 * s + m) + noise(),
          200 * std::sin(3 * s + m) + noise(), 900 + 100 * m + 50 * std::sin(s) + noise();
      if (m == 1 && i >= 60 && i < 70) t.positions_mm.row(i).setConstant(std::nan(""));
    }
    take.tracks.push_back(std::move(t));
  }
  return take;
}

// A hip, thigh, shin and foot, swinging.
Take BvhTake() {
  std::string text =
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n JOINT Thigh\n {\n  OFFSET 10 0 0\n  CHANNELS 3 Zrotation "
      "Xrotation Yrotation\n  JOINT Shin\n  {\n   OFFSET 0 -40 0\n   CHANNELS 3 Zrotation "
      "Xrotation Yrotation\n   JOINT Foot\n   {\n    OFFSET 0 -40 0\n    CHANNELS 3 Zrotation "
      "Xrotation Yrotation\n    End Site\n    {\n     OFFSET 0 0 10\n    }\n   }\n  }\n }\n}\n";
  text += fmt::format("MOTION\nFrames: {}\nFrame Time: {}\n", kFrames, 1.0 / kRate);
  for (int i = 0; i < kFrames; ++i) {
    const double s = i / kRate;
    text += fmt::format("{} 90 {} 0 {} 0 {} 0 0 {} 0 0 0 {} 0\n", 20 * s, 5 * std::sin(s),
                        10 * std::sin(2 * s), 30 * std::sin(3 * s), 20 + 20 * std::sin(3 * s),
                        10 * std::cos(2 * s));
  }
  Result<TakeRead> read = ParseBvh(text, "fuzz.bvh");
  if (!read.ok()) {
    std::fprintf(stderr, "view_drive_fuzz: the generated BVH: %s\n",
                 read.status().ToString().c_str());
    std::abort();
  }
  return read->take;
}

// A take fitted and opened as `mocap view` opens it, with its first marker selected at the
// middle of the take.
struct Prepared {
  view::ViewerState state;
};

Prepared Prepare(Take take) {
  std::vector<std::string> warnings;
  Result<std::vector<MarkerMotions>> fitted =
      tool::FitTakeForEdits(take, FitOptions{}, "fuzz", &warnings);
  if (!fitted.ok()) {
    std::fprintf(stderr, "view_drive_fuzz: fit: %s\n", fitted.status().ToString().c_str());
    std::abort();
  }
  Prepared p;
  p.state.SetFindings(view::FindFitFindings(take, *fitted, FitOptions{}));
  p.state.document = view::Document::Open(take, std::move(fitted).value(), {}, "none").value();
  p.state.options.width_px = 480;
  p.state.options.height_px = 400;
  p.state.camera.up = take.bvh ? view::UpAxis::kY : view::UpAxis::kZ;
  p.state.time_s = p.state.TimeOfFrame((p.state.FirstFrame() + p.state.LastFrame()) / 2);
  p.state.selection.push_back(0);
  view::FrameSelection(&p.state);
  return p;
}

const Prepared& Markers() {
  static const Prepared* p = new Prepared(Prepare(MarkerTake()));
  return *p;
}
const Prepared& Skeleton() {
  static const Prepared* p = new Prepared(Prepare(BvhTake()));
  return *p;
}

[[noreturn]] void Lost(const std::string& what, const std::string& list) {
  std::fprintf(stderr, "view_drive_fuzz: %s\nthe list:\n%s\n", what.c_str(), list.c_str());
  std::abort();
}

// What `mocap view` writes at the end, in memory; a saved list that does not read back, or
// does not reopen on the take, is lost work.
void WriteOutputs(const view::ViewerState& s) {
  const std::string list = tool::EditListText(s.document.AppliedEdits());
  Result<std::vector<Edit>> back = tool::ParseEditList(list, "saved.json");
  if (!back.ok()) Lost("the saved edit list does not read back: " + back.status().ToString(), list);
  Result<view::Document> reopened =
      view::Document::Open(s.document.take(), s.document.fitted(), *back, "saved.json");
  if (!reopened.ok())
    Lost("the saved edit list does not reopen: " + reopened.status().ToString(), list);
  (void)view::RenderFrame(s);
  for (const char* out : {"out.csv", "out.bvh"}) {
    if (!s.document.take().bvh && std::string(out) == "out.bvh") continue;
    std::vector<std::string> warnings;
    Result<Take> edited = view::EditedOutputTake(s.document, out, &warnings);
    if (!edited.ok()) continue;  // refused with a message, as mocap edit refuses it
    std::vector<std::string> format_warnings;
    (void)FormatTake(*edited, out, &format_warnings);
  }
}

// Seed scripts: from each marker's screen position, a drag with each modifier, then undo,
// redo, a save; time scale and velocity tools (keys) and a drag of the range's bars.
void WriteSeeds(const std::string& dir, const view::ViewerState& s, const char* tag, int* n) {
  const Camera camera = s.SceneCamera();
  const char* mods[] = {"", " ctrl", " shift", " alt", " ctrl shift"};
  const char* tools[] = {"", "key 2\n", "key 3\n", "key 4\n"};
  for (size_t k = 0; k < s.document.markers().size(); ++k) {
    const Eigen::Vector2d px = camera.Project(s.PositionAt(k));
    if (!px.allFinite()) continue;
    for (const char* tool : tools) {
      for (const char* mod : mods) {
        std::string script = std::string(tag) + tool;
        script += fmt::format("down {} {}{}\n", px.x(), px.y(), mod);
        for (int i = 1; i <= 4; ++i)
          script += fmt::format("move {} {}{}\n", px.x() + 6 * i, px.y() - 4 * i, mod);
        script += fmt::format("up {} {}{}\nkey z\nkey y\nkey w\nkey .\nkey x\n", px.x() + 24,
                              px.y() - 16, mod);
        const std::string path = fmt::format("{}/seed-{:03}.txt", dir, (*n)++);
        if (!std::filesystem::exists(path)) std::ofstream(path) << script;
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  for (int i = 1; i < *argc; ++i) {
    const std::string a = (*argv)[i];
    std::error_code ec;
    if (!a.empty() && a[0] != '-' && std::filesystem::is_directory(a, ec)) {
      int n = 0;
      WriteSeeds(a, Markers().state, "", &n);
      WriteSeeds(a, Skeleton().state, "#bvh\n", &n);
      break;
    }
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Result<std::vector<view::InputEvent>> events = view::ParseEventScript(text, "fuzz.txt");
  if (!events.ok() || events->size() > kMaxEvents) return 0;
  const bool bvh = text.find("#bvh") != std::string::npos;
  view::ViewerState state = (bvh ? Skeleton() : Markers()).state;
  int saves = 0;
  view::Controller controller(&state, [&saves](const view::ViewerState& s) {
    ++saves;
    (void)tool::EditListText(s.document.AppliedEdits());
    return Status::Ok();
  });
  for (const view::InputEvent& e : *events) {  // as ReplayEvents (window.h) replays them
    if (controller.Handle(e)) break;
  }
  controller.CancelDrag();
  WriteOutputs(state);
  static const bool verbose = std::getenv("VIEW_DRIVE_FUZZ_VERBOSE") != nullptr;
  if (verbose)
    std::fprintf(stderr, "view_drive_fuzz: %s, %zu events, %zu of %zu edits applied, %d saves\n",
                 bvh ? "bvh" : "markers", events->size(), state.document.applied_count(),
                 state.document.edit_count(), saves);
  return 0;
}
