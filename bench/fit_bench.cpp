// Fitting speed on the case: the walk-like marker of tests/generated_tracks.h
// (1.3 m/s meandering path, 25 mm bob at 1.8 Hz, 20 mm sway at 0.9 Hz), Gaussian noise
// sigma 0.5 mm per axis, 1000 Hz for 10 minutes: 600,000 samples. Throughput in samples
// per second (items_per_second):
//   BM_EstimateNoise      the noise estimate alone;
//   BM_SegmentPath        the Schneider-style segmentation of Q alone;
//   BM_SegmentationAndS   FitTrack without the Ceres refinement: noise, outliers,
//                         segmentation, S (the "segmentation plus S");
//   BM_RefinePath         the Ceres refinement alone, from that segmentation;
//   BM_FitTrack           the whole fit as `mocap fit` runs it;
//   BM_ReadWalkCsv        reading the walk as `mocap fit` reads it (ReadTake of the CSV
//                         that --write-walk writes, from the page cache, in $TMPDIR);
//   BM_ReadAndFit         that read and the fit: `mocap fit` in-process without its JSON.
// `fit_bench --write-walk=FILE.csv` writes the track instead (bench/scipy_side_by_side.sh).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "generated_tracks.h"
#include "huge_pages.h"
#include "mocap/fit/fit.h"
#include "mocap/fit/noise.h"
#include "mocap/fit/refine_path.h"
#include "mocap/fit/segment_path.h"
#include "mocap/io/csv.h"
#include "mocap/io/take_file.h"
#include "run_benchmarks.h"

namespace {

constexpr double kRate = 1000.0;

const mocap::testing::GeneratedTrack& Walk() {
  static const mocap::testing::GeneratedTrack walk =
      mocap::testing::Generate(mocap::testing::TrackKind::kWalk, 600.0, kRate, 0.5, 7);
  return walk;
}

std::vector<double> Times() {
  std::vector<double> times(static_cast<size_t>(Walk().noisy.FrameCount()));
  for (size_t i = 0; i < times.size(); ++i) times[i] = static_cast<double>(i) / kRate;
  return times;
}

// The segmentation options FitTrack uses by default on this track.
mocap::SegmentPathOptions PathOptions() {
  mocap::SegmentPathOptions o;
  o.tolerance_mm = mocap::AutomaticTolerance(
      mocap::EstimateNoise(Walk().noisy.positions_mm).sigma_mm, Walk().noisy.FrameCount());
  return o;
}

void BM_EstimateNoise(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(mocap::EstimateNoise(Walk().noisy.positions_mm).sigma_mm);
  state.SetItemsProcessed(state.iterations() * Walk().noisy.FrameCount());
}
BENCHMARK(BM_EstimateNoise)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_SegmentPath(benchmark::State& state) {
  const std::vector<double> times = Times();
  const mocap::SegmentPathOptions o = PathOptions();
  int segments = 0;
  for (auto _ : state)
    segments = mocap::SegmentPath(Walk().noisy.positions_mm, times, o).value().path.SegmentCount();
  state.SetItemsProcessed(state.iterations() * Walk().noisy.FrameCount());
  state.counters["segments"] = segments;
}
BENCHMARK(BM_SegmentPath)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_SegmentationAndS(benchmark::State& state) {
  mocap::FitOptions o;
  o.refine_path = false;
  o.segment_noise_test = false;  // the segmentation the default fit uses (no noise test)
  mocap::TrackFit fit;
  for (auto _ : state) fit = mocap::FitTrack(Walk().noisy, kRate, 0, o).value();
  state.SetItemsProcessed(state.iterations() * Walk().noisy.FrameCount());
  state.counters["segments"] = fit.segments;
  state.counters["graph_keys"] = fit.graph_keys;
}
BENCHMARK(BM_SegmentationAndS)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_RefinePath(benchmark::State& state) {
  const std::vector<double> times = Times();
  const mocap::SegmentPathOptions o = PathOptions();
  const mocap::PathSegmentation start =
      mocap::SegmentPath(Walk().noisy.positions_mm, times, o).value();
  mocap::RefinePathOptions refine;
  refine.tolerance_mm = o.tolerance_mm;
  refine.noise_sigma_mm = 0.5;
  mocap::RefineReport report;
  for (auto _ : state) {
    state.PauseTiming();
    mocap::PathSegmentation seg = start;
    state.ResumeTiming();
    report =
        mocap::RefinePath(Walk().noisy.positions_mm, std::move(seg), {}, refine).value().report;
  }
  state.SetItemsProcessed(state.iterations() * Walk().noisy.FrameCount());
  state.counters["segments"] = start.path.SegmentCount();
  state.counters["lm_iterations"] = report.solver_iterations;
  state.counters["reverted"] = report.reverted_segments;
}
BENCHMARK(BM_RefinePath)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_FitTrack(benchmark::State& state) {
  mocap::TrackFit fit;
  for (auto _ : state) fit = mocap::FitTrack(Walk().noisy, kRate, 0).value();
  state.SetItemsProcessed(state.iterations() * Walk().noisy.FrameCount());
  state.counters["segments"] = fit.segments;
  state.counters["graph_keys"] = fit.graph_keys;
}
BENCHMARK(BM_FitTrack)->Unit(benchmark::kMillisecond)->Iterations(3);

mocap::Status WriteWalk(const std::string& path) {
  mocap::Take take;
  take.frame_rate_hz = kRate;
  take.tracks.push_back(Walk().noisy);
  return mocap::WriteCsv(take, path);
}

// The walk as a CSV file in $TMPDIR, written once (removed at exit).
const std::string& WalkCsv() {
  static const std::string path = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string p = std::string(tmp != nullptr ? tmp : "/tmp") + "/mocap_fit_bench_walk.csv";
    if (!WriteWalk(p).ok()) p.clear();
    std::atexit([] { std::remove(WalkCsv().c_str()); });
    return p;
  }();
  return path;
}

void BM_ReadWalkCsv(benchmark::State& state) {
  if (WalkCsv().empty()) return state.SkipWithError("cannot write the walk's CSV");
  for (auto _ : state) benchmark::DoNotOptimize(mocap::ReadTake(WalkCsv()).value().take);
  state.SetItemsProcessed(state.iterations() * Walk().noisy.FrameCount());
}
BENCHMARK(BM_ReadWalkCsv)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_ReadAndFit(benchmark::State& state) {
  if (WalkCsv().empty()) return state.SkipWithError("cannot write the walk's CSV");
  mocap::TrackFit fit;
  for (auto _ : state) {
    const mocap::TakeRead read = mocap::ReadTake(WalkCsv()).value();
    fit = mocap::FitTrack(read.take.tracks[0], read.take.frame_rate_hz, read.take.first_frame)
              .value();
  }
  state.SetItemsProcessed(state.iterations() * Walk().noisy.FrameCount());
  state.counters["segments"] = fit.segments;
}
BENCHMARK(BM_ReadAndFit)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

// BENCHMARK_MAIN, after the huge-page re-exec that the mocap tool does too
// (MOCAP_NO_HUGEPAGES=1 measures without it).
int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--write-walk=", 13) == 0) {
      const mocap::Status written = WriteWalk(argv[i] + 13);
      if (!written.ok()) {
        std::fprintf(stderr, "fit_bench: %s\n", written.ToString().c_str());
        return 1;
      }
      return 0;
    }
  }
  mocap::tool::ReexecWithHugePages(argv);
  Walk();  // generated once, outside the timings
  return mocap::bench::RunBenchmarks(&argc, argv);
}
