// The library call that mocap.fit wraps, for bench/python_fit_bench.py: every marker of a
// take file fitted with FitTrack, one after the other, as `mocap fit` and the module fit
// them (default options). `fit_take_bench TAKE [benchmark flags]`; the take is read once,
// outside the timing.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "mocap/fit/fit.h"
#include "mocap/io/take_file.h"
#include "run_benchmarks.h"

namespace {

mocap::Take g_take;

void BM_FitEveryMarker(benchmark::State& state) {
  for (auto _ : state) {
    int64_t segments = 0;
    for (const mocap::Track& track : g_take.tracks) {
      if (!track.IsMarker()) continue;
      mocap::Result<mocap::TrackFit> fit =
          mocap::FitTrack(track, g_take.frame_rate_hz, g_take.first_frame);
      if (!fit.ok()) {
        state.SkipWithError(fit.status().ToString().c_str());
        return;
      }
      segments += fit->segments;
    }
    benchmark::DoNotOptimize(segments);
  }
}
BENCHMARK(BM_FitEveryMarker)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') {
    std::fprintf(stderr, "usage: fit_take_bench TAKE [benchmark flags]\n");
    return 2;
  }
  mocap::Result<mocap::TakeRead> read = mocap::ReadTake(argv[1]);
  if (!read.ok()) {
    std::fprintf(stderr, "fit_take_bench: %s\n", read.status().ToString().c_str());
    return 1;
  }
  g_take = std::move(read->take);
  argv[1] = argv[0];
  ++argv;
  --argc;
  return mocap::bench::RunBenchmarks(&argc, argv);
}
