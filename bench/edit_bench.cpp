// Interactive edit speed (the editing issue's targets): one drag update re-applies an edit
// from the start state and resamples the affected range.
//   BM_DragTemporalTranslate  one marker, 10 minutes at 120 Hz (72,000 frames), fitted
//   BM_DragVelocity           the same with velocity control
//   BM_DragSpatialTranslate   the same with a spatial move (keep duration), prepared once
//                             per drag (SpatialTranslation::Prepare) and applied per update
//   BM_SpatialTranslateUnprepared  the same move made from scratch each time
//   BM_DragAllMarkers         temporal translation on all 50 markers of a 60 s take
//                             (the first marker's edit, the others by its time warp)
// Each iteration uses a different drag value, as a mouse would.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "generated_tracks.h"
#include "huge_pages.h"
#include "mocap/edit/edit_list.h"
#include "mocap/edit/graph_edit.h"
#include "mocap/edit/path_edit.h"
#include "mocap/fit/fit.h"
#include "mocap/motion/resample.h"
#include "run_benchmarks.h"

namespace {

constexpr double kRate = 120.0;

mocap::Motion FitWalk(double seconds, const Eigen::Vector3d& offset, uint64_t seed) {
  mocap::testing::GeneratedTrack g =
      mocap::testing::Generate(mocap::testing::TrackKind::kWalk, seconds, kRate, 0.5, seed);
  g.noisy.positions_mm.rowwise() += offset.transpose();
  return std::move(mocap::FitTrack(g.noisy, kRate, 0).value().pieces[0].motion);
}

const mocap::Motion& LongWalk() {
  static const mocap::Motion m = FitWalk(600.0, Eigen::Vector3d::Zero(), 3);
  return m;
}

const std::vector<mocap::MarkerMotions>& Take50() {
  static const std::vector<mocap::MarkerMotions> take = [] {
    std::vector<mocap::MarkerMotions> markers;
    for (int k = 0; k < 50; ++k) {
      markers.push_back({"M" + std::to_string(k),
                         {FitWalk(60.0, Eigen::Vector3d(0, 30.0 * k, 10.0 * (k % 7)), 100 + k)}});
    }
    return markers;
  }();
  return take;
}

// A 1 s range in the middle of the motion, edited at its centre.
mocap::TimeRange Range(const mocap::Motion& m) {
  const double mid = 0.5 * (m.StartTime() + m.EndTime());
  return {mid - 0.5, mid + 0.5};
}

template <typename EditFn>
void Drag(benchmark::State& state, EditFn edit) {
  const mocap::Motion& m = LongWalk();
  const mocap::TimeRange r = Range(m);
  const mocap::FrameTimes frames = mocap::FrameTimesWithin(r.start_s, r.end_s, kRate);
  int i = 0;
  for (auto _ : state) {
    const double drag = 5.0 + (i++ % 20);  // mm, or mm/s
    mocap::Motion e = edit(m, 0.5 * (r.start_s + r.end_s), drag, r).value();
    benchmark::DoNotOptimize(mocap::Resample(e, frames).data());
  }
  state.counters["frames"] = static_cast<double>(frames.count);
  state.counters["S_keys"] = m.graph().curve().SegmentCount() + 1;
  state.counters["Q_segments"] = m.path().curve().SegmentCount();
}

void BM_DragTemporalTranslate(benchmark::State& state) {
  Drag(state, [](const mocap::Motion& m, double t, double d, mocap::TimeRange r) {
    return mocap::TemporalTranslate(m, t, d, r);
  });
}
BENCHMARK(BM_DragTemporalTranslate)->Unit(benchmark::kMicrosecond);

void BM_DragVelocity(benchmark::State& state) {
  Drag(state, [](const mocap::Motion& m, double t, double d, mocap::TimeRange r) {
    return mocap::ChangeVelocity(m, t, d, r);
  });
}
BENCHMARK(BM_DragVelocity)->Unit(benchmark::kMicrosecond);

// A drag prepares its spatial translation once (the falloff carried to u depends on the
// start state only); each update applies it.
void BM_DragSpatialTranslate(benchmark::State& state) {
  const mocap::Motion& m = LongWalk();
  const mocap::TimeRange r = Range(m);
  const mocap::SpatialTranslation prepared =
      mocap::SpatialTranslation::Prepare(m, 0.5 * (r.start_s + r.end_s), r, mocap::Keep::kDuration)
          .value();
  Drag(state, [&prepared](const mocap::Motion&, double, double d, mocap::TimeRange) {
    return prepared.Apply(Eigen::Vector3d(0, 0, d));
  });
}
BENCHMARK(BM_DragSpatialTranslate)->Unit(benchmark::kMicrosecond);

void BM_SpatialTranslateUnprepared(benchmark::State& state) {
  Drag(state, [](const mocap::Motion& m, double t, double d, mocap::TimeRange r) {
    return mocap::SpatialTranslate(m, t, Eigen::Vector3d(0, 0, d), r, mocap::Keep::kDuration);
  });
}
BENCHMARK(BM_SpatialTranslateUnprepared)->Unit(benchmark::kMicrosecond);

void BM_DragAllMarkers(benchmark::State& state) {
  const std::vector<mocap::MarkerMotions>& start = Take50();
  const mocap::TimeRange r = Range(start[0].pieces[0]);
  const mocap::FrameTimes frames = mocap::FrameTimesWithin(r.start_s, r.end_s, kRate);
  mocap::Edit e;
  e.op = mocap::EditOp::kTemporalTranslate;
  e.time_s = 0.5 * (r.start_s + r.end_s);
  e.range = r;
  int i = 0;
  std::vector<std::string> warnings;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<mocap::MarkerMotions> markers = start;  // the drag's start state
    state.ResumeTiming();
    e.delta_mm = 5.0 + (i++ % 20);
    if (!mocap::ApplyEdit(e, kRate, &markers, &warnings).ok()) state.SkipWithError("edit failed");
    for (const mocap::MarkerMotions& m : markers)
      benchmark::DoNotOptimize(mocap::Resample(m.pieces[0], frames).data());
  }
  state.counters["markers"] = 50;
  state.counters["frames"] = static_cast<double>(frames.count);
}
BENCHMARK(BM_DragAllMarkers)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  mocap::tool::ReexecWithHugePages(argv);
  LongWalk();  // fitted once, outside the timings
  Take50();
  return mocap::bench::RunBenchmarks(&argc, argv);
}
