// mocap view's latency targets (issue 15): from an input event to the redrawn frame during a
// 200-event drag on a 60 s, 50-marker, 120 Hz take (median <= 16 ms, 99th percentile
// <= 33 ms), and opening that take (fit as `mocap edit` fits it, the first frame) <= 1.5 s.
// The drag is replayed headless through the controller, as --script does, and the frame
// rendered after every event, as the window does.
//   BM_ViewDragLatency  one iteration: the drag's 200 events; counters median_ms, p99_ms
//   BM_ViewOpen         fit and first frame (the take generated in memory, not read)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "controller.h"
#include "edit_job.h"
#include "fit_findings.h"
#include "generated_tracks.h"
#include "huge_pages.h"
#include "renderer.h"
#include "run_benchmarks.h"

namespace {

constexpr double kRate = 120.0;

// 50 walking markers, 60 s each, 30 mm apart.
const mocap::Take& Take50() {
  static const mocap::Take take = [] {
    mocap::Take t;
    t.frame_rate_hz = kRate;
    for (int k = 0; k < 50; ++k) {
      mocap::testing::GeneratedTrack g = mocap::testing::Generate(
          mocap::testing::TrackKind::kWalk, 60.0, kRate, 0.5, 100 + static_cast<uint64_t>(k));
      g.noisy.positions_mm.rowwise() += Eigen::RowVector3d(0, 30.0 * k, 10.0 * (k % 7));
      g.noisy.name = "M" + std::to_string(k);
      t.tracks.push_back(std::move(g.noisy));
    }
    return t;
  }();
  return take;
}

// As `mocap view` opens a take: fitted as `mocap edit` fits it, the fit's findings (the
// warnings), the document.
mocap::view::ViewerState Open() {
  std::vector<std::string> warnings;
  mocap::view::ViewerState s;
  std::vector<mocap::MarkerMotions> fitted =
      mocap::tool::FitTakeForEdits(Take50(), {}, "bench", &warnings).value();
  std::vector<mocap::view::MarkerFindings> findings =
      mocap::view::FindFitFindings(Take50(), fitted, mocap::FitOptions{});
  s.document = mocap::view::Document::Open(Take50(), std::move(fitted), {}, "none").value();
  s.SetFindings(std::move(findings));
  s.time_s = 30.0;
  s.selection = {0};
  mocap::view::FrameSelection(&s);
  return s;
}

void BM_ViewOpen(benchmark::State& state) {
  for (auto _ : state) {
    mocap::view::ViewerState s = Open();
    benchmark::DoNotOptimize(mocap::view::RenderFrame(s).value().image.data);
  }
}
BENCHMARK(BM_ViewOpen)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_ViewDragLatency(benchmark::State& state) {
  mocap::view::ViewerState s = Open();
  s.camera.target = s.PositionAt(0);
  s.camera.distance_mm = 3000.0;
  mocap::view::Controller c(&s, nullptr);
  const mocap::Camera camera = s.SceneCamera();
  const mocap::Motion& m = s.document.markers()[0].pieces.front();
  const Eigen::Vector2d from = camera.Project(m.Position(30.0)),
                        to = camera.Project(m.Position(30.3));
  std::vector<double> ms;
  for (auto _ : state) {
    ms.clear();
    for (int i = 0; i < 200; ++i) {
      mocap::view::InputEvent e;
      e.kind = i == 0 ? mocap::view::EventKind::kDown
                      : (i == 199 ? mocap::view::EventKind::kUp : mocap::view::EventKind::kMove);
      e.px = from + (to - from) * (i / 199.0);
      const auto t0 = std::chrono::steady_clock::now();
      c.Handle(e);
      benchmark::DoNotOptimize(mocap::view::RenderFrame(s).value().image.data);
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    state.PauseTiming();
    c.Handle([] {  // undo the committed edit, so that every iteration drags the same take
      mocap::view::InputEvent z;
      z.kind = mocap::view::EventKind::kKey;
      z.key = 'z';
      return z;
    }());
    state.ResumeTiming();
  }
  std::sort(ms.begin(), ms.end());
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["p99_ms"] = ms[static_cast<size_t>(0.99 * static_cast<double>(ms.size()))];
  state.counters["edits"] = static_cast<double>(s.document.edit_count());
}
BENCHMARK(BM_ViewDragLatency)->Unit(benchmark::kMillisecond)->Iterations(3);

// `x` on 12 chosen frames of the selected marker at 30 s (a remove_samples edit: the
// stretch refilled, its 60 s piece refitted), then the redrawn frame; undone between runs.
void BM_ViewRemoveSamples(benchmark::State& state) {
  mocap::view::ViewerState s = Open();
  mocap::view::Controller c(&s, nullptr);
  const auto key = [](int k) {
    mocap::view::InputEvent e;
    e.kind = mocap::view::EventKind::kKey;
    e.key = k;
    return e;
  };
  for (auto _ : state) {
    s.sample_span = mocap::FrameRange{3600, 3611};
    c.Handle(key('x'));
    benchmark::DoNotOptimize(mocap::view::RenderFrame(s).value().image.data);
    state.PauseTiming();
    if (s.document.applied_count() != 1) state.SkipWithError("the removal was refused");
    c.Handle(key('z'));
    state.ResumeTiming();
  }
}
BENCHMARK(BM_ViewRemoveSamples)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

int main(int argc, char** argv) {
  mocap::tool::ReexecWithHugePages(argv);
  return mocap::bench::RunBenchmarks(&argc, argv);
}
