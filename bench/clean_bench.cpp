// The cleanup issue's single-take target: a 60-second, 50-marker, 120 Hz take (360,000
// samples) cleaned end to end in under 1 s. CleanTake fits the markers in parallel on every
// core it is given: `taskset -c 0 clean_bench` gives the one-core figure beside it.
//   BM_CleanTake        CleanTake alone, on the take in memory;
//   BM_CleanEndToEnd    read the C3D, clean, write the cleaned C3D (what `mocap clean`
//                       does, without the report), through a file in $TMPDIR;
//   BM_PlotSet          the take's full picture set and page, as `--plots` draws them
//                       (gap map, four all-marker path views, three markers' path, graph
//                       and residual pictures; PNG files in $TMPDIR), from its cleanup.
// The take: generated walks (σ 0.5 mm) with, per marker, a 0.2 s gap (filled), a 1 s gap
// (left) and three 40 mm spikes, all seeded.
// `clean_bench --write-take=FILE.c3d [--seconds=S] [--markers=M]` writes such a take
// instead (bench/batch_scaling.sh makes its batch from it).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "generated_tracks.h"
#include "huge_pages.h"
#include "mocap/clean/clean.h"
#include "mocap/io/take_file.h"
#include "plots.h"
#include "run_benchmarks.h"

namespace {

constexpr double kRate = 120.0;

mocap::Take MakeTake(double seconds, int markers) {
  mocap::Take take;
  take.frame_rate_hz = kRate;
  for (int k = 0; k < markers; ++k) {
    mocap::testing::GeneratedTrack g = mocap::testing::Generate(
        mocap::testing::TrackKind::kWalk, seconds, kRate, 0.5, 1000 + static_cast<uint64_t>(k));
    mocap::Track t = g.noisy;
    t.name = "M" + std::to_string(k);
    t.positions_mm.rowwise() += Eigen::RowVector3d(0.0, 40.0 * k, 5.0 * (k % 9));
    const int64_t n = t.FrameCount();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    auto gap = [&](int64_t first, int64_t count) {
      for (int64_t i = first; i < std::min(n, first + count); ++i)
        t.positions_mm.row(i).setConstant(nan);
    };
    gap((n / 5 + 37 * k) % (n - 200), static_cast<int64_t>(0.2 * kRate));
    gap((3 * n / 5 + 53 * k) % (n - 200), static_cast<int64_t>(1.0 * kRate));
    for (int s = 1; s <= 3; ++s) {
      const int64_t i = (s * n / 4 + 11 * k) % n;
      if (t.IsValid(i)) t.positions_mm(i, 2) += 40.0;
    }
    take.tracks.push_back(std::move(t));
  }
  return take;
}

const mocap::Take& Take60s() {
  static const mocap::Take take = MakeTake(60.0, 50);
  return take;
}

std::string TempPath(const char* name) {
  const char* tmp = std::getenv("TMPDIR");
  return std::string(tmp != nullptr ? tmp : "/tmp") + "/" + name;
}

void BM_CleanTake(benchmark::State& state) {
  const mocap::Take& take = Take60s();
  for (auto _ : state) {
    mocap::Result<mocap::CleanResult> r = mocap::CleanTake(take);
    if (!r.ok()) state.SkipWithError(r.status().ToString().c_str());
    benchmark::DoNotOptimize(r);
  }
  state.counters["samples"] =
      static_cast<double>(take.FrameCount() * static_cast<int64_t>(take.tracks.size()));
  state.counters["samples_per_s"] = benchmark::Counter(
      static_cast<double>(take.FrameCount() * static_cast<int64_t>(take.tracks.size())),
      benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_CleanTake)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CleanEndToEnd(benchmark::State& state) {
  const std::string in = TempPath("mocap_clean_bench_in.c3d"),
                    out = TempPath("mocap_clean_bench_out.c3d");
  if (mocap::Status s = mocap::WriteTake(Take60s(), in); !s.ok()) {
    state.SkipWithError(s.ToString().c_str());
    return;
  }
  for (auto _ : state) {
    mocap::Result<mocap::TakeRead> read = mocap::ReadTake(in);
    if (!read.ok()) {
      state.SkipWithError(read.status().ToString().c_str());
      break;
    }
    mocap::Result<mocap::CleanResult> r = mocap::CleanTake(read->take);
    if (!r.ok() || !mocap::WriteTake(r->take, out).ok()) {
      state.SkipWithError("clean or write failed");
      break;
    }
  }
  std::remove(in.c_str());
  std::remove(out.c_str());
}
BENCHMARK(BM_CleanEndToEnd)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PlotSet(benchmark::State& state) {
  const mocap::Take& take = Take60s();
  const mocap::CleanResult clean = mocap::CleanTake(take).value();
  mocap::tool::PlotRequest request;
  request.dir = TempPath("mocap_clean_bench_plots");
  request.stem = "take";
  request.title = "generated take";
  request.input = &take;
  request.clean = &clean;
  size_t files = 0;
  for (auto _ : state) {
    mocap::Result<mocap::tool::PlotSet> set = mocap::tool::WritePlots(request);
    if (!set.ok()) {
      state.SkipWithError(set.status().ToString().c_str());
      break;
    }
    files = set->files.size();
  }
  state.counters["pictures"] = static_cast<double>(files);
  std::filesystem::remove_all(request.dir);
}
BENCHMARK(BM_PlotSet)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  std::string write;
  double seconds = 60.0;
  int markers = 50;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--write-take=", 13) == 0) write = argv[i] + 13;
    if (std::strncmp(argv[i], "--seconds=", 10) == 0) seconds = std::atof(argv[i] + 10);
    if (std::strncmp(argv[i], "--markers=", 10) == 0) markers = std::atoi(argv[i] + 10);
  }
  if (!write.empty()) {
    const mocap::Status s = mocap::WriteTake(MakeTake(seconds, markers), write);
    if (!s.ok()) {
      std::fprintf(stderr, "clean_bench: %s\n", s.ToString().c_str());
      return 1;
    }
    return 0;
  }
  mocap::tool::ReexecWithHugePages(argv);
  Take60s();  // generated once, outside the timings
  return mocap::bench::RunBenchmarks(&argc, argv);
}
