// Fitting speed on the case: a walk-like marker (1.3 m/s meandering path, 25 mm bob
// at 1.8 Hz, 20 mm sway at 0.9 Hz), Gaussian noise sigma 0.5 mm per axis, 1000 Hz for 10
// minutes: 600,000 samples. Throughput in samples per second (items_per_second).
#include <cmath>
#include <random>

#include <benchmark/benchmark.h>

#include "mocap/fit/fit.h"
#include "mocap/fit/noise.h"
#include "mocap/fit/segment_path.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

const mocap::Track& Walk() {
  static const mocap::Track track = [] {
    const int n = 600000;
    const double rate = 1000.0;
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 0.5);
    mocap::Track t;
    t.name = "WALK";
    t.positions_mm.resize(n, 3);
    for (int i = 0; i < n; ++i) {
      const double s = i / rate;
      // Back and forth along x in a 25 m room at about 1.3 m/s, meandering in y.
      t.positions_mm.row(i) << 12500 * std::sin(1300.0 * s / 12500) + noise(rng),
          400 * std::sin(2 * kPi * s / 8) + 20 * std::sin(2 * kPi * 0.9 * s) + noise(rng),
          950 + 25 * std::sin(2 * kPi * 1.8 * s) + noise(rng);
    }
    return t;
  }();
  return track;
}

void BM_EstimateNoise(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(mocap::EstimateNoise(Walk().positions_mm).sigma_mm);
  state.SetItemsProcessed(state.iterations() * Walk().FrameCount());
}
BENCHMARK(BM_EstimateNoise)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_SegmentPath(benchmark::State& state) {
  const mocap::Track& t = Walk();
  std::vector<double> times(static_cast<size_t>(t.FrameCount()));
  for (size_t i = 0; i < times.size(); ++i) times[i] = static_cast<double>(i) / 1000.0;
  mocap::SegmentPathOptions o;
  o.tolerance_mm = mocap::AutomaticTolerance(0.5, t.FrameCount());
  o.noise_sigma_mm = 0.5;
  int segments = 0;
  for (auto _ : state) segments = mocap::SegmentPath(t.positions_mm, times, o).value().path.SegmentCount();
  state.SetItemsProcessed(state.iterations() * t.FrameCount());
  state.counters["segments"] = segments;
}
BENCHMARK(BM_SegmentPath)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_FitTrack(benchmark::State& state) {
  const mocap::Track& t = Walk();
  int segments = 0;
  for (auto _ : state) segments = mocap::FitTrack(t, 1000.0, 0).value().segments;
  state.SetItemsProcessed(state.iterations() * t.FrameCount());
  state.counters["segments"] = segments;
}
BENCHMARK(BM_FitTrack)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
