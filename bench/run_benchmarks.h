// The end of every benchmark program's main, after its own set-up (the huge-page re-exec the
// mocap tool does too, data made once outside the timings): Google Benchmark's flags read,
// an unknown one refused, the chosen benchmarks run. BENCHMARK_MAIN's body, callable after
// that set-up.
#pragma once

#include <benchmark/benchmark.h>

namespace mocap::bench {

// 0, or 1 for a flag Google Benchmark does not know (it has printed which).
inline int RunBenchmarks(int* argc, char** argv) {
  benchmark::Initialize(argc, argv);
  if (benchmark::ReportUnrecognizedArguments(*argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace mocap::bench
