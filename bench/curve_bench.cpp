// The curve core's costs: evaluating Q, building the arc-length table, A⁻¹ (exact and table,
// random and sequential), and resampling a whole track P(t_i) = Q(A⁻¹(S(t_i))).
//
// The track: 10 minutes of a walk-like marker (1.3 m/s meandering path, 25 mm bob at 1.8 Hz,
// 20 mm sway at 0.9 Hz), a path knot every 9th sample at 120 Hz (about the segment density
// of a noise-aware fit, 13 segments a second), resampled at 120 Hz: 72,000 frames.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "mocap/fit/interpolate.h"
#include "mocap/motion/resample.h"
#include "run_benchmarks.h"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRateHz = 120.0;
constexpr int kFrames = 72000;
constexpr int kKnotEvery = 9;

const mocap::Motion& WalkMotion() {
  static const mocap::Motion motion = [] {
    const int n = kFrames / kKnotEvery + 1;
    Eigen::MatrixX3d p(n, 3);
    for (int i = 0; i < n; ++i) {
      const double t = i * kKnotEvery / kRateHz;
      p.row(i) << 1300.0 * std::cos(0.05 * t) * 20.0,
          400.0 * std::sin(2 * kPi * t / 8) + 20 * std::sin(2 * kPi * 0.9 * t),
          950.0 + 25.0 * std::sin(2 * kPi * 1.8 * t);
    }
    // x meanders back and forth over 10 minutes; speed about 1.3 m/s on average.
    return mocap::InterpolateMotion(p, 0.0, kRateHz / kKnotEvery).value();
  }();
  return motion;
}

void BM_EvaluateQ(benchmark::State& state) {
  const mocap::PiecewiseBezier3& q = WalkMotion().path().curve();
  std::mt19937 rng(1);
  std::vector<mocap::CurveParameter> at(4096);
  for (auto& a : at) a = {static_cast<int>(rng() % q.SegmentCount()), (rng() % 1000) / 1000.0};
  size_t i = 0;
  for (auto _ : state) {
    const mocap::CurveParameter& a = at[i++ & 4095];
    benchmark::DoNotOptimize(q.segment(a.segment).Evaluate(a.t));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EvaluateQ);

void BM_ArcLengthBuildPerSegment(benchmark::State& state) {
  const mocap::PiecewiseBezier3& q = WalkMotion().path().curve();
  for (auto _ : state) {
    mocap::ArcLength a(q);
    benchmark::DoNotOptimize(a.TotalLength());
  }
  state.SetItemsProcessed(state.iterations() * q.SegmentCount());
  const mocap::ArcLength a(q);
  state.counters["pieces_per_segment"] = static_cast<double>(a.PieceCount()) / q.SegmentCount();
}
BENCHMARK(BM_ArcLengthBuildPerSegment)->Unit(benchmark::kMillisecond);

template <bool kExact, bool kSequential>
void BM_Inverse(benchmark::State& state) {
  const mocap::ArcLength& a = WalkMotion().path().arc_length();
  std::vector<double> s(65536);
  std::mt19937_64 rng(2);
  for (size_t i = 0; i < s.size(); ++i) {
    s[i] = kSequential ? a.TotalLength() * i / s.size()
                       : a.TotalLength() * ((rng() >> 11) * 0x1.0p-53);
  }
  mocap::ArcLength::Cursor cursor;
  size_t i = 0;
  for (auto _ : state) {
    const double si = s[i++ & 65535];
    mocap::ArcLength::Cursor* c = kSequential ? &cursor : nullptr;
    benchmark::DoNotOptimize(kExact ? a.Inverse(si, c) : a.InverseFast(si, c));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Inverse<true, false>)->Name("BM_InverseExact/random");
BENCHMARK(BM_Inverse<true, true>)->Name("BM_InverseExact/sequential");
BENCHMARK(BM_Inverse<false, false>)->Name("BM_InverseTable/random");
BENCHMARK(BM_Inverse<false, true>)->Name("BM_InverseTable/sequential");

void BM_ResampleTrackPerFrame(benchmark::State& state) {
  const mocap::Motion& m = WalkMotion();
  const mocap::FrameTimes frames = mocap::FrameTimesWithin(m.StartTime(), m.EndTime(), kRateHz);
  mocap::ResampleOptions options;
  options.exact_inverse = state.range(0) != 0;
  for (auto _ : state) {
    Eigen::MatrixX3d p = mocap::Resample(m, frames, options);
    benchmark::DoNotOptimize(p.data());
  }
  state.SetItemsProcessed(state.iterations() * frames.count);
  state.SetLabel(options.exact_inverse ? "exact A^-1" : "table A^-1");
}
BENCHMARK(BM_ResampleTrackPerFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) { return mocap::bench::RunBenchmarks(&argc, argv); }
