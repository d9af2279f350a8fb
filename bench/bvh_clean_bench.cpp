// The cleanup of a BVH take, as `mocap clean X.bvh -o Y.bvh` runs it on the CMU walks
// (38 joints, 120 Hz; read from ../shared/data/capture or $MOCAP_CAPTURE_DIR, skipped with a
// message without it):
//   BM_CleanBvhTake/1    CleanTake on cmu_131_01 (994 frames), the take in memory;
//   BM_CleanBvhTake/3    the same on cmu_131_03 (1,102 frames);
//   BM_CleanBvhRotations/1, /3   the rotations' part alone (CleanBvhRotations: every joint's
//                        wraps, flips and spikes), where the library has it.
// The code compiles against the library before the rotation cleanup too (CleanTake only), so
// that the same benchmark gives the before and after of docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "huge_pages.h"
#include "mocap/clean/clean.h"
#include "mocap/io/take_file.h"
#include "run_benchmarks.h"
#if __has_include("mocap/clean/bvh_rotations.h")
#include "mocap/clean/bvh_rotations.h"
#define MOCAP_HAS_BVH_ROTATIONS 1
#endif

namespace {

const mocap::Take* Load(int file) {
  static mocap::Take takes[2];
  static bool tried[2] = {false, false}, ok[2] = {false, false};
  const int i = file == 1 ? 0 : 1;
  if (!tried[i]) {
    tried[i] = true;
    const char* env = std::getenv("MOCAP_CAPTURE_DIR");
    const std::string dir = env != nullptr ? env : MOCAP_SOURCE_DIR "/../shared/data/capture";
    mocap::Result<mocap::TakeRead> read =
        mocap::ReadTake(dir + (file == 1 ? "/cmu_131_01.bvh" : "/cmu_131_03.bvh"));
    if (read.ok()) {
      takes[i] = std::move(read->take);
      ok[i] = true;
    }
  }
  return ok[i] ? &takes[i] : nullptr;
}

void BM_CleanBvhTake(benchmark::State& state) {
  const mocap::Take* take = Load(static_cast<int>(state.range(0)));
  if (take == nullptr) {
    state.SkipWithError("no cmu_131_0N.bvh in ../shared/data/capture or $MOCAP_CAPTURE_DIR");
    return;
  }
  for (auto _ : state) {
    mocap::Result<mocap::CleanResult> r = mocap::CleanTake(*take);
    if (!r.ok()) {
      state.SkipWithError(r.status().message().c_str());
      return;
    }
    benchmark::DoNotOptimize(r->take.tracks.data());
  }
  state.counters["frames"] = static_cast<double>(take->FrameCount());
}
BENCHMARK(BM_CleanBvhTake)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime();

#ifdef MOCAP_HAS_BVH_ROTATIONS
void BM_CleanBvhRotations(benchmark::State& state) {
  const mocap::Take* take = Load(static_cast<int>(state.range(0)));
  if (take == nullptr) {
    state.SkipWithError("no cmu_131_0N.bvh in ../shared/data/capture or $MOCAP_CAPTURE_DIR");
    return;
  }
  for (auto _ : state) {
    mocap::Result<mocap::BvhRotationClean> r = mocap::CleanBvhRotations(*take->bvh);
    if (!r.ok()) {
      state.SkipWithError(r.status().message().c_str());
      return;
    }
    benchmark::DoNotOptimize(r->record.motion.data());
  }
}
BENCHMARK(BM_CleanBvhRotations)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime();
#endif

}  // namespace

int main(int argc, char** argv) {
  mocap::tool::ReexecWithHugePages(argv);
  return mocap::bench::RunBenchmarks(&argc, argv);
}
