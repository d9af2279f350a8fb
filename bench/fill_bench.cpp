// How well CleanTake fills gaps on real data, beside a linear fill and a local cubic (4
// valid frames a side, QTM's polynomial fill) in the same run: gaps of 4, 12, 30 and 60
// frames (and end gaps) punched into valid stretches of every .c3d/.trc/.csv in the real
// capture folder (tests/fill_harness.h), the truth kept, the take cleaned with the default
// options (max_gap_s raised to cover 60 frames at the file's rate), every fill scored.
//
// Prints, once, before the timings:
//   - per gap length (interior gaps; then split by "has a rigid partner"; then end gaps):
//     gaps, filled, pooled RMS of ours / linear / cubic, ours/cubic, gaps worse than their
//     linear fill by > 1 mm, gaps worse than their cubic, and the largest move of a valid
//     sample within 8 frames of a gap (and the largest excess over the marker's tolerance);
//   - one line per file; the worst fills and the largest neighbour moves, with file,
//     marker and frames (numbered as the file numbers them).
// Then BM_CleanPunchedTake times CleanTake on one punched file ($MOCAP_FILL_BENCH_FILE,
// default btk_Gait.c3d).
//
// The folder: $MOCAP_CAPTURE_DIR, else ../shared/data/capture beside the project (skipped
// with a message when absent). $MOCAP_FILL_SEED, $MOCAP_FILL_GAPS_PER_LENGTH (default 2)
// and $MOCAP_FILL_CONCURRENT (the share of markers gapped at any frame, default 0.15; 0:
// no limit, every marker punched at once) change the sites.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "fill_harness.h"
#include "mocap/clean/clean.h"
#include "mocap/io/take_file.h"
#include "run_benchmarks.h"

namespace {

namespace fs = std::filesystem;
using mocap::testing::FillSummary;
using mocap::testing::GapKind;
using mocap::testing::GapScore;

std::string CaptureDir() {
  const char* env = std::getenv("MOCAP_CAPTURE_DIR");
  return env != nullptr ? env : MOCAP_SOURCE_DIR "/../shared/data/capture";
}

mocap::testing::FillHarnessOptions HarnessOptions() {
  mocap::testing::FillHarnessOptions o;
  o.gaps_per_length = 2;
  o.max_concurrent_fraction = 0.15;
  if (const char* c = std::getenv("MOCAP_FILL_CONCURRENT"))
    o.max_concurrent_fraction = std::atof(c);
  if (const char* s = std::getenv("MOCAP_FILL_SEED")) o.seed = std::strtoull(s, nullptr, 0);
  if (const char* g = std::getenv("MOCAP_FILL_GAPS_PER_LENGTH"))
    o.gaps_per_length = std::max(1, std::atoi(g));
  return o;
}

// Points that are not markers (a C3D's angles, forces, moments, powers: Track::kind, set
// by the reader) get no gaps.
std::vector<bool> NonMarkerTracks(const mocap::Take& take) {
  std::vector<bool> skip;
  for (const mocap::Track& t : take.tracks) skip.push_back(!t.IsMarker());
  return skip;
}

struct FileRun {
  std::string file;
  double rate_hz = 0.0;
  int64_t frames = 0, first_frame_number = 0;
  size_t tracks = 0, skipped_tracks = 0, partnered_tracks = 0;
  mocap::testing::FillRun run;
};

struct Scored {
  const FileRun* file;
  const GapScore* score;
};

double Ratio(double a, double b) { return b > 0.0 ? a / b : 0.0; }

void PrintSummaries(const char* title, const std::vector<FillSummary>& rows, bool baselines) {
  std::printf("\n%s\n", title);
  if (baselines) {
    std::printf("  %4s %6s %6s | %9s %9s %9s %9s | %9s %9s | %8s %8s | %9s %9s %9s\n", "len",
                "gaps", "filled", "ours_rms", "lin_rms", "cub_rms", "ours/cub", "ours_max",
                "cub_max", "worse_lin", "worse_cub", "max_move", "moves>tol", "max_over");
  } else {
    std::printf("  %-10s %4s %6s %6s | %9s %9s | %9s %9s %9s\n", "kind", "len", "gaps", "filled",
                "ours_rms", "ours_max", "max_move", "moves>tol", "max_over");
  }
  for (const FillSummary& f : rows) {
    if (baselines) {
      std::printf(
          "  %4lld %6lld %6lld | %9.2f %9.2f %9.2f %9.2f | %9.1f %9.1f | %8lld %8lld | %9.2f %9lld "
          "%9.2f\n",
          static_cast<long long>(f.length), static_cast<long long>(f.gaps),
          static_cast<long long>(f.filled), f.ours.rms_mm(), f.linear.rms_mm(), f.cubic.rms_mm(),
          Ratio(f.ours.rms_mm(), f.cubic.rms_mm()), f.ours.max_mm, f.cubic.max_mm,
          static_cast<long long>(f.worse_than_linear), static_cast<long long>(f.worse_than_cubic),
          f.max_neighbour_move_mm, static_cast<long long>(f.moves_over_tolerance),
          f.max_move_over_tolerance_mm);
    } else {
      std::printf("  %-10s %4lld %6lld %6lld | %9.2f %9.1f | %9.2f %9lld %9.2f\n",
                  mocap::testing::GapKindName(f.kind), static_cast<long long>(f.length),
                  static_cast<long long>(f.gaps), static_cast<long long>(f.filled), f.ours.rms_mm(),
                  f.ours.max_mm, f.max_neighbour_move_mm,
                  static_cast<long long>(f.moves_over_tolerance), f.max_move_over_tolerance_mm);
    }
  }
}

std::string Frames(const FileRun& f, const mocap::FrameRange& r) {
  return std::to_string(f.first_frame_number + r.first) + "-" +
         std::to_string(f.first_frame_number + r.last);
}

// $MOCAP_FILL_DUMP=FILE:MARKER prints that marker's punched gaps frame by frame (truth,
// ours, linear, cubic, with 8 frames either side), to look at a fill.
void DumpGaps(const std::vector<FileRun>& runs) {
  const char* env = std::getenv("MOCAP_FILL_DUMP");
  if (env == nullptr) return;
  const std::string spec = env;
  const size_t colon = spec.find(':');
  if (colon == std::string::npos) return;
  const std::string file = spec.substr(0, colon), marker = spec.substr(colon + 1);
  for (const FileRun& f : runs) {
    if (f.file != file) continue;
    mocap::Result<mocap::TakeRead> read = mocap::ReadTake(CaptureDir() + "/" + file);
    if (!read.ok()) return;
    const mocap::Take& truth = read->take;
    for (const GapScore& s : f.run.scores) {
      if (s.marker != marker) continue;
      const size_t k = static_cast<size_t>(s.site.track);
      const mocap::FrameRange g = s.site.rows;
      const mocap::Track& t = truth.tracks[k];
      const mocap::Track& c = f.run.cleaned.take.tracks[k];
      const Eigen::MatrixX3d lin = mocap::testing::LinearFill(f.run.punched.tracks[k], g);
      const Eigen::MatrixX3d cub = mocap::testing::LocalCubicFill(f.run.punched.tracks[k], g, 4, 8);
      std::printf("%s %s %s gap %s (%lld frames), filled %s, tolerance %.2f mm\n", file.c_str(),
                  marker.c_str(), mocap::testing::GapKindName(s.site.kind), Frames(f, g).c_str(),
                  static_cast<long long>(g.size()), s.filled ? "yes" : "no", s.tolerance_mm);
      std::printf("  %6s %s | %-26s | %-26s | %-26s | %-26s\n", "frame", " ", "truth", "ours",
                  "linear", "cubic");
      for (int64_t i = std::max<int64_t>(0, g.first - 8);
           i <= std::min(t.FrameCount() - 1, g.last + 8); ++i) {
        const bool in = i >= g.first && i <= g.last;
        auto xyz = [](const Eigen::RowVector3d& p) {
          char b[64];
          std::snprintf(b, sizeof b, "%8.1f %8.1f %8.1f", p.x(), p.y(), p.z());
          return std::string(b);
        };
        const Eigen::RowVector3d nan3 =
            Eigen::RowVector3d::Constant(std::numeric_limits<double>::quiet_NaN());
        std::printf("  %6lld %s | %s | %s | %s | %s\n",
                    static_cast<long long>(f.first_frame_number + i), in ? "*" : " ",
                    xyz(t.positions_mm.row(i)).c_str(), xyz(c.positions_mm.row(i)).c_str(),
                    xyz(in ? Eigen::RowVector3d(lin.row(i - g.first)) : nan3).c_str(),
                    xyz(in ? Eigen::RowVector3d(cub.row(i - g.first)) : nan3).c_str());
      }
    }
  }
}

void PrintTable() {
  const std::vector<std::string> files = mocap::testing::CaptureTakeFiles(CaptureDir());
  if (files.empty()) {
    std::printf(
        "fill_bench: no real capture files at %s (they live in ../shared/data/capture beside the "
        "project, or set MOCAP_CAPTURE_DIR); table skipped\n",
        CaptureDir().c_str());
    return;
  }
  const mocap::testing::FillHarnessOptions base = HarnessOptions();
  std::printf(
      "fill_bench: %zu files in %s; seed 0x%llx, %d gap(s) per marker and length, margin %d "
      "frames, "
      "local cubic through %d valid frames a side\n",
      files.size(), CaptureDir().c_str(), static_cast<unsigned long long>(base.seed),
      base.gaps_per_length, base.margin, base.cubic_side);
  std::printf(
      "CleanTake: default options, max_gap_s = max(0.5, 61 frames / rate). Errors in mm against "
      "the "
      "punched samples (raw, with their noise). RMS pooled over the frames of the filled gaps; the "
      "baselines over the same gaps.\n");

  std::vector<FileRun> runs;
  runs.reserve(files.size());
  for (const std::string& path : files) {
    mocap::Result<mocap::TakeRead> read = mocap::ReadTake(path);
    const std::string name = fs::path(path).filename().string();
    if (!read.ok()) {
      std::printf("  %-44s skipped: %s\n", name.c_str(), read.status().ToString().c_str());
      continue;
    }
    const mocap::Take& take = read->take;
    mocap::testing::FillHarnessOptions o = base;
    o.skip_track = NonMarkerTracks(take);
    mocap::Result<mocap::testing::FillRun> run = mocap::testing::RunFillHarness(take, o);
    if (!run.ok()) {
      std::printf("  %-44s CleanTake failed: %s\n", name.c_str(), run.status().ToString().c_str());
      continue;
    }
    FileRun f;
    f.file = name;
    f.rate_hz = take.frame_rate_hz;
    f.frames = take.FrameCount();
    f.first_frame_number = take.first_frame + take.frame_number_base;
    f.tracks = take.tracks.size();
    f.skipped_tracks =
        static_cast<size_t>(std::count(o.skip_track.begin(), o.skip_track.end(), true));
    const std::vector<bool> partner = mocap::testing::RigidPartners(take);
    for (size_t k = 0; k < partner.size(); ++k)
      f.partnered_tracks += partner[k] && !o.skip_track[k] ? 1 : 0;
    f.run = std::move(run).value();
    runs.push_back(std::move(f));
  }

  std::vector<GapScore> all;
  std::vector<Scored> scored;
  for (const FileRun& f : runs) {
    for (const GapScore& s : f.run.scores) {
      all.push_back(s);
      scored.push_back({&f, &s});
    }
  }
  auto interior = [](const GapScore& s) { return s.site.kind == GapKind::kInterior; };
  PrintSummaries("Interior gaps, all files", mocap::testing::Summarize(all, interior), true);
  PrintSummaries(
      "Interior gaps, markers with a rigid partner (distance sd <= 2 mm to another marker)",
      mocap::testing::Summarize(
          all, [&](const GapScore& s) { return interior(s) && s.has_rigid_partner; }),
      true);
  PrintSummaries("Interior gaps, markers without one",
                 mocap::testing::Summarize(
                     all, [&](const GapScore& s) { return interior(s) && !s.has_rigid_partner; }),
                 true);
  PrintSummaries("End gaps (the first / last frames of a marker's run at the take's start / end)",
                 mocap::testing::Summarize(all, [&](const GapScore& s) { return !interior(s); }),
                 false);

  std::printf("\nPer file (interior gaps, all lengths pooled)\n");
  std::printf("  %-40s %6s %6s %5s %5s %5s | %5s %6s | %8s %8s %8s | %5s %8s %5s | %8s\n", "file",
              "rate", "frames", "mark", "skip", "rigid", "gaps", "filled", "ours_rms", "lin_rms",
              "cub_rms", "w_lin", "max_move", ">tol", "clean_ms");
  for (const FileRun& f : runs) {
    std::vector<GapScore> mine(f.run.scores.begin(), f.run.scores.end());
    int64_t gaps = 0, filled = 0, worse = 0, over = 0;
    mocap::testing::ErrorStats ours, lin, cub;
    double move = 0.0;
    for (const FillSummary& s : mocap::testing::Summarize(mine, interior)) {
      gaps += s.gaps;
      filled += s.filled;
      worse += s.worse_than_linear;
      over += s.moves_over_tolerance;
      ours.Merge(s.ours);
      lin.Merge(s.linear);
      cub.Merge(s.cubic);
      move = std::max(move, s.max_neighbour_move_mm);
    }
    std::printf(
        "  %-40s %6.1f %6lld %5zu %5zu %5zu | %5lld %6lld | %8.2f %8.2f %8.2f | %5lld %8.2f %5lld "
        "| %8.1f\n",
        f.file.c_str(), f.rate_hz, static_cast<long long>(f.frames), f.tracks - f.skipped_tracks,
        f.skipped_tracks, f.partnered_tracks, static_cast<long long>(gaps),
        static_cast<long long>(filled), ours.rms_mm(), lin.rms_mm(), cub.rms_mm(),
        static_cast<long long>(worse), move, static_cast<long long>(over),
        1000.0 * f.run.clean_seconds);
  }

  // Per file and length: the pooled RMS of ours / linear / cubic.
  std::printf("\nPer file and length (interior gaps): RMS ours / linear / cubic, mm\n");
  std::printf("  %-40s", "file");
  for (int L : base.lengths) std::printf(" | %8s %-17d", "len", L);
  std::printf("\n");
  for (const FileRun& f : runs) {
    const std::vector<FillSummary> rows = mocap::testing::Summarize(f.run.scores, interior);
    std::printf("  %-40s", f.file.c_str());
    for (int L : base.lengths) {
      const FillSummary* r = nullptr;
      for (const FillSummary& x : rows) r = x.length == L ? &x : r;
      if (r == nullptr || r->filled == 0)
        std::printf(" | %26s", "-");
      else
        std::printf(" | %8.2f %8.2f %8.2f", r->ours.rms_mm(), r->linear.rms_mm(),
                    r->cubic.rms_mm());
    }
    std::printf("\n");
  }

  // The pooled RMS is dominated by a few runaway fills: the per-gap RMS's median and 90th
  // percentile show the typical gap.
  std::printf("\nPer-gap RMS over the filled interior gaps: median / 90th percentile, mm\n");
  std::printf("  %4s | %17s | %17s | %17s | %s\n", "len", "ours", "linear", "cubic",
              "gaps ours < cubic");
  for (int L : base.lengths) {
    std::vector<double> o, l, c;
    int64_t better = 0;
    for (const GapScore& s : all) {
      if (!interior(s) || s.site.length() != L || !s.filled) continue;
      o.push_back(s.ours.rms_mm());
      l.push_back(s.linear.rms_mm());
      c.push_back(s.cubic.rms_mm());
      better += s.ours.rms_mm() < s.cubic.rms_mm() ? 1 : 0;
    }
    if (o.empty()) continue;
    auto q = [](std::vector<double> v, double p) {
      std::sort(v.begin(), v.end());
      return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
    };
    std::printf("  %4d | %8.2f %8.2f | %8.2f %8.2f | %8.2f %8.2f | %lld of %zu\n", L, q(o, 0.5),
                q(o, 0.9), q(l, 0.5), q(l, 0.9), q(c, 0.5), q(c, 0.9),
                static_cast<long long>(better), o.size());
  }

  // Moves beyond the tolerance: at a row the cleanup removed as a spike (then filled), or at
  // a kept row (which the position guarantee should hold to the tolerance).
  {
    int64_t spike = 0, kept = 0, unfilled_rows = 0;
    double kept_max = 0.0;
    for (const GapScore& s : all) {
      unfilled_rows += s.neighbour_rows_unfilled;
      if (s.neighbour_move_row < 0 || s.tolerance_mm <= 0.0 ||
          s.neighbour_move_mm <= s.tolerance_mm + 1e-9)
        continue;
      if (s.neighbour_move_is_outlier) {
        ++spike;
      } else {
        ++kept;
        kept_max = std::max(kept_max, s.neighbour_move_mm - s.tolerance_mm);
      }
    }
    std::printf(
        "\nGaps whose largest neighbour move exceeds the tolerance: %lld at a row removed as a "
        "spike, %lld at a "
        "kept row (largest excess %.3f mm); valid neighbour rows left empty: %lld\n",
        static_cast<long long>(spike), static_cast<long long>(kept), kept_max,
        static_cast<long long>(unfilled_rows));
  }

  // The worst fills: by how much ours exceeds the linear fill (RMS), filled interior gaps.
  std::vector<Scored> fills;
  for (const Scored& s : scored) {
    if (s.score->filled && s.score->linear.available()) fills.push_back(s);
  }
  std::sort(fills.begin(), fills.end(), [](const Scored& a, const Scored& b) {
    return a.score->ours.rms_mm() - a.score->linear.rms_mm() >
           b.score->ours.rms_mm() - b.score->linear.rms_mm();
  });
  std::printf("\nWorst fills (ours RMS minus linear RMS), top 15\n");
  std::printf("  %-40s %-18s %4s %11s | %8s %8s %8s %8s\n", "file", "marker", "len", "frames",
              "ours_rms", "ours_max", "lin_rms", "cub_rms");
  for (size_t i = 0; i < std::min<size_t>(15, fills.size()); ++i) {
    const Scored& s = fills[i];
    std::printf("  %-40s %-18s %4lld %11s | %8.2f %8.2f %8.2f %8.2f\n", s.file->file.c_str(),
                s.score->marker.c_str(), static_cast<long long>(s.score->site.length()),
                Frames(*s.file, s.score->site.rows).c_str(), s.score->ours.rms_mm(),
                s.score->ours.max_mm, s.score->linear.rms_mm(), s.score->cubic.rms_mm());
  }

  std::vector<Scored> moves = scored;
  std::sort(moves.begin(), moves.end(), [](const Scored& a, const Scored& b) {
    return a.score->neighbour_move_mm - a.score->tolerance_mm >
           b.score->neighbour_move_mm - b.score->tolerance_mm;
  });
  std::printf(
      "\nLargest moves of a valid sample within %d frames of a gap (minus the marker's tolerance), "
      "top 15\n",
      base.margin);
  std::printf("  %-40s %-18s %-10s %4s %11s | %7s %8s %7s %7s\n", "file", "marker", "kind", "len",
              "gap", "frame", "move", "tol", "spike?");
  for (size_t i = 0; i < std::min<size_t>(15, moves.size()); ++i) {
    const Scored& s = moves[i];
    if (s.score->neighbour_move_row < 0) continue;
    std::printf("  %-40s %-18s %-10s %4lld %11s | %7lld %8.2f %7.2f %7s\n", s.file->file.c_str(),
                s.score->marker.c_str(), mocap::testing::GapKindName(s.score->site.kind),
                static_cast<long long>(s.score->site.length()),
                Frames(*s.file, s.score->site.rows).c_str(),
                static_cast<long long>(s.file->first_frame_number + s.score->neighbour_move_row),
                s.score->neighbour_move_mm, s.score->tolerance_mm,
                s.score->neighbour_move_is_outlier ? "yes" : "no");
  }
  std::printf("\n");
  DumpGaps(runs);
  std::fflush(stdout);
}

// Issue 30's table: gaps of 0.1 to 2 s (converted to frames per file), 4 markers gapped at
// once, derived points taken out, the default cleanup beside linear, local cubic, a plain
// 3-donor rigid fill and a plain PCA fill (tests/fill_harness.h, RunDurationHarness); a gap
// the cleanup leaves open is charged the linear fill's error. Per take and pooled: RMS mm,
// ours / linear / cubic / rigid / pca; then the expected errors against the true ones.
void PrintDurationTable() {
  const std::vector<std::string> files = mocap::testing::CaptureTakeFiles(CaptureDir());
  if (files.empty()) return;
  mocap::testing::DurationHarnessOptions o;
  if (const char* g = std::getenv("MOCAP_FILL_GROUPS")) o.groups_per_duration = std::atoi(g);
  std::printf(
      "\nGaps by duration (issue 30): %d windows of %d markers gapped at once per duration and "
      "take; RMS mm ours / linear / cubic / rigid3 / pca (open gaps charged linear); 'filled' "
      "= filled of gaps\n",
      o.groups_per_duration, o.markers_per_group);
  std::printf("  %-40s", "file");
  for (double d : o.durations_s) std::printf(" | %-38.2f", d);
  std::printf("\n");
  std::vector<mocap::testing::DurationScore> all;
  int64_t within2 = 0, rated = 0;
  for (const std::string& path : files) {
    mocap::Result<mocap::TakeRead> read = mocap::ReadTake(path);
    if (!read.ok()) continue;
    mocap::Result<mocap::testing::DurationRun> run =
        mocap::testing::RunDurationHarness(read->take, o);
    if (!run.ok() || run->scores.empty()) continue;
    std::printf("  %-40s", fs::path(path).filename().string().c_str());
    for (size_t d = 0; d < o.durations_s.size(); ++d) {
      const mocap::testing::DurationSummary s = mocap::testing::SummarizeDuration(run->scores, d);
      if (s.gaps == 0) {
        std::printf(" | %-38s", "-");
        continue;
      }
      std::printf(" | %6.1f %6.1f %6.1f %6.1f %6.1f %3lld/%-3lld", s.ours.rms_mm(),
                  s.linear.rms_mm(), s.cubic.rms_mm(), s.rigid.rms_mm(), s.pca.rms_mm(),
                  static_cast<long long>(s.filled), static_cast<long long>(s.gaps));
    }
    std::printf("   (%.0f ms cleaning)\n", 1000.0 * run->clean_seconds);
    for (const mocap::testing::DurationScore& x : run->scores) {
      if (!x.filled || !std::isfinite(x.expected_error_mm)) continue;
      ++rated;
      const double truth = x.ours.rms_mm();
      within2 += x.expected_error_mm <= 2.0 * truth && truth <= 2.0 * x.expected_error_mm;
    }
    all.insert(all.end(), run->scores.begin(), run->scores.end());
  }
  std::printf("  %-40s", "pooled");
  for (size_t d = 0; d < o.durations_s.size(); ++d) {
    const mocap::testing::DurationSummary s = mocap::testing::SummarizeDuration(all, d);
    std::printf(" | %6.1f %6.1f %6.1f %6.1f %6.1f %3lld/%-3lld", s.ours.rms_mm(), s.linear.rms_mm(),
                s.cubic.rms_mm(), s.rigid.rms_mm(), s.pca.rms_mm(),
                static_cast<long long>(s.filled), static_cast<long long>(s.gaps));
  }
  std::printf("\n  expected_error_mm within a factor 2 of the true RMS: %lld of %lld fills\n\n",
              static_cast<long long>(within2), static_cast<long long>(rated));
  std::fflush(stdout);
}

// CleanTake alone on one punched file (what the table's clean_ms column measures once).
void BM_CleanPunchedTake(benchmark::State& state) {
  const char* env = std::getenv("MOCAP_FILL_BENCH_FILE");
  const std::string path = CaptureDir() + "/" + (env != nullptr ? env : "btk_Gait.c3d");
  mocap::Result<mocap::TakeRead> read = mocap::ReadTake(path);
  if (!read.ok()) {
    state.SkipWithError(("no take to time: " + read.status().ToString()).c_str());
    for (auto _ : state) {
    }
    return;
  }
  mocap::testing::FillHarnessOptions o = HarnessOptions();
  o.skip_track = NonMarkerTracks(read->take);
  const mocap::Take punched =
      mocap::testing::PunchGaps(read->take, mocap::testing::ChooseGapSites(read->take, o));
  const mocap::CleanOptions options = mocap::testing::FillCleanOptions(read->take, o);
  for (auto _ : state) {
    mocap::Result<mocap::CleanResult> r = mocap::CleanTake(punched, options);
    if (!r.ok()) state.SkipWithError(r.status().ToString().c_str());
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_CleanPunchedTake)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  mocap::bench::AddBuildContext();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  PrintTable();
  PrintDurationTable();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
