// C3D reading and writing speed on a large generated file: 500 markers x 25,000 frames at
// 100 Hz, float storage, 1 % gaps: 200 MB. Generated once per run into the temporary folder
// (TMPDIR or /tmp), read back from the page cache. Throughput is reported in file bytes per
// second (bytes_per_second). The program re-executes itself with glibc's huge-page tunable,
// as the mocap tool does (tools/common/huge_pages.h).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "huge_pages.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/c3d.h"
#include "run_benchmarks.h"

namespace {

constexpr int kMarkers = 500;
constexpr int kFrames = 25000;

std::string g_big_file;  // removed at the end of main

const std::string& BigFile() {
  static const std::string path = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string p =
        std::string(tmp ? tmp : "/tmp") + "/mocap_bench_" + std::to_string(::getpid()) + ".c3d";
    mocap::Take take;
    take.frame_rate_hz = 100.0;
    for (int m = 0; m < kMarkers; ++m) {
      mocap::Track t;
      t.name = "M" + std::to_string(m);
      t.positions_mm.resize(kFrames, 3);
      t.residuals.resize(kFrames);
      for (int f = 0; f < kFrames; ++f) {
        const double s = 0.01 * f + m;
        t.positions_mm.row(f) << 1000 * std::cos(s), 1000 * std::sin(s),
            900 + 100 * std::sin(3 * s);
        t.residuals[f] = 0.5;
        if ((f + 7 * m) % 100 == 0) t.positions_mm.row(f).setConstant(NAN);  // 1 % gaps
      }
      take.tracks.push_back(std::move(t));
    }
    const mocap::Status s = mocap::WriteC3d(take, p);
    if (!s.ok()) std::fprintf(stderr, "%s\n", s.ToString().c_str());
    g_big_file = p;
    return p;
  }();
  return path;
}

int64_t FileSize(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  std::fseek(f, 0, SEEK_END);
  const long n = std::ftell(f);
  std::fclose(f);
  return n;
}

void BM_ReadC3d(benchmark::State& state) {
  const std::string& path = BigFile();
  const int64_t bytes = FileSize(path);
  mocap::ReadC3d(path).value();  // warm the page cache
  for (auto _ : state) {
    mocap::Result<mocap::TakeRead> r = mocap::ReadC3d(path);
    benchmark::DoNotOptimize(r.ok());
  }
  state.SetBytesProcessed(state.iterations() * bytes);
  state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_ReadC3d)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_FormatC3d(benchmark::State& state) {
  const mocap::Take take = mocap::ReadC3d(BigFile()).value().take;
  int64_t bytes = 0;
  for (auto _ : state) {
    mocap::Result<std::string> out = mocap::FormatC3d(take);
    bytes = static_cast<int64_t>(out->size());
    benchmark::DoNotOptimize(out->data());
  }
  state.SetBytesProcessed(state.iterations() * bytes);
}
BENCHMARK(BM_FormatC3d)->Unit(benchmark::kMillisecond)->Iterations(3);

// Encoding plus the atomic write (temporary file, fsync, rename): includes the disk.
void BM_WriteC3dToDisk(benchmark::State& state) {
  const mocap::Take take = mocap::ReadC3d(BigFile()).value().take;
  const std::string out = BigFile() + ".out.c3d";
  for (auto _ : state) {
    const mocap::Status s = mocap::WriteC3d(take, out);
    benchmark::DoNotOptimize(s.ok());
  }
  state.SetBytesProcessed(state.iterations() * FileSize(out));
  std::remove(out.c_str());
}
BENCHMARK(BM_WriteC3dToDisk)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

// BENCHMARK_MAIN, after the huge-page re-exec that the mocap tool does too (MOCAP_NO_HUGEPAGES=1
// measures without it).
int main(int argc, char** argv) {
  mocap::tool::ReexecWithHugePages(argv);
  const int status = mocap::bench::RunBenchmarks(&argc, argv);
  if (!g_big_file.empty()) std::remove(g_big_file.c_str());
  return status;
}
