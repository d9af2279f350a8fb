// The end of every benchmark program's main, after its own set-up (the huge-page re-exec the
// mocap tool does too, data made once outside the timings): Google Benchmark's flags read,
// an unknown one refused, the chosen benchmarks run. BENCHMARK_MAIN's body, callable after
// that set-up.
//
// Google Benchmark warns "Library was built as DEBUG": Debian's libbenchmark is built so.
// That concerns the library's own loop and bookkeeping, not the code measured, which is
// built with the project's flags (Release: -O3, NDEBUG, unless configured otherwise); the
// benchmarks here time whole calls of microseconds to seconds, against which the loop's
// overhead (measured: a few ns an iteration) does not show. The context printed says so.
#pragma once

#include <benchmark/benchmark.h>

namespace mocap::bench {

// Says in the benchmark's context whether the code measured is optimised (the library's
// own DEBUG warning is printed beside it).
inline void AddBuildContext() {
  benchmark::AddCustomContext(
      "mocap_code",
#ifdef NDEBUG
      "optimised (NDEBUG); the DEBUG warning is about Debian's libbenchmark itself"
#else
      "NOT optimised: assertions on (configure with -DCMAKE_BUILD_TYPE=Release)"
#endif
  );
}

// 0, or 1 for a flag Google Benchmark does not know (it has printed which).
inline int RunBenchmarks(int* argc, char** argv) {
  AddBuildContext();
  benchmark::Initialize(argc, argv);
  if (benchmark::ReportUnrecognizedArguments(*argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace mocap::bench
