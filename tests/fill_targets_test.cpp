// The cleanup's targets on the real capture files (issue 13), asserted on what the user
// gets: gaps of 4, 12, 30 and 60 frames (and end gaps) punched into valid stretches of every
// .c3d/.trc/.csv in ../shared/data/capture, the truth kept, the take cleaned, every fill
// scored beside a linear fill and a local cubic (4 valid frames a side) in the same run
// (tests/fill_harness.h). bench/fill_bench prints the same run as tables.
//
// And idempotence: cleaning a cleaned take removes no spike, fills nothing and moves no
// sample by more than its tolerance.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "capture_data.h"
#include "fill_harness.h"
#include "mocap/clean/clean.h"
#include "mocap/io/take_file.h"

namespace mocap::testing {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> CaptureTakes() {
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(CaptureDir())) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (e.is_regular_file() && (ext == ".c3d" || ext == ".trc" || ext == ".csv")) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<bool> NonMarkers(const Take& take) {
  std::vector<bool> skip;
  for (const Track& t : take.tracks) skip.push_back(!t.IsMarker());
  return skip;
}

TEST(FillTargets, OnTheRealFilesFillsBeatTheBaselinesAndLeaveNeighboursAlone) {
  MOCAP_NEED_CAPTURE_DATA();
  std::vector<GapScore> all;
  std::map<std::string, std::vector<GapScore>> by_file;
  for (const std::string& path : CaptureTakes()) {
    Result<TakeRead> read = ReadTake(path);
    ASSERT_TRUE(read.ok()) << read.status().ToString();
    FillHarnessOptions o;
    o.gaps_per_length = 2;
    o.max_concurrent_fraction = 0.15;
    o.skip_track = NonMarkers(read->take);
    Result<FillRun> run = RunFillHarness(read->take, o);
    ASSERT_TRUE(run.ok()) << path << ": " << run.status().ToString();
    const std::string name = fs::path(path).filename().string();
    for (GapScore& s : run->scores) {
      s.marker = name + " " + s.marker;
      all.push_back(s);
    }
  }
  ASSERT_GT(all.size(), 1000u) << "too few gap sites for the targets to mean anything";
  auto interior = [](const GapScore& s) { return s.site.kind == GapKind::kInterior; };
  for (const FillSummary& f : Summarize(all, interior)) {
    SCOPED_TRACE("interior gaps of " + std::to_string(f.length) + " frames");
    // Nearly every gap is filled (a gap is left only when no fill passed its check).
    EXPECT_GE(static_cast<double>(f.filled), 0.98 * static_cast<double>(f.gaps));
    // Pooled over all files, at most the local cubic's RMS.
    EXPECT_LE(f.ours.rms_mm(), f.cubic.rms_mm()) << "linear " << f.linear.rms_mm();
  }
  // Where a marker has a rigid partner, long gaps are filled much better than a cubic.
  for (const FillSummary& f : Summarize(all, [&](const GapScore& s) { return interior(s) && s.has_rigid_partner; })) {
    if (f.length < 30) continue;
    SCOPED_TRACE("interior gaps of " + std::to_string(f.length) + " frames with a rigid partner");
    EXPECT_LE(f.ours.rms_mm(), 0.7 * f.cubic.rms_mm());
  }
  // No fill is far worse than the straight line between its ends.
  int64_t worse = 0, filled = 0;
  for (const GapScore& s : all) {
    if (!interior(s) || !s.filled || !s.linear.available()) continue;
    ++filled;
    if (s.ours.rms_mm() > s.linear.rms_mm() + 1.0) ++worse;
  }
  EXPECT_LE(static_cast<double>(worse), 0.01 * static_cast<double>(filled))
      << worse << " of " << filled << " fills are worse than their linear fill by more than 1 mm RMS";
  // Samples outside a fill move by at most the marker's tolerance (none dragged along),
  // unless the cleanup removed them as spikes.
  for (const GapScore& s : all) {
    if (s.neighbour_move_row < 0 || s.neighbour_move_is_outlier) continue;
    EXPECT_LE(s.neighbour_move_mm, s.tolerance_mm + 1e-9)
        << s.marker << " row " << s.neighbour_move_row << " next to the gap at rows " << s.site.rows.first << "-" << s.site.rows.last;
  }
  // End gaps are filled (rigidly) where partners exist: some of them.
  const std::vector<FillSummary> ends = Summarize(all, [&](const GapScore& s) { return !interior(s); });
  int64_t end_filled = 0;
  for (const FillSummary& f : ends) end_filled += f.filled;
  EXPECT_GT(end_filled, 0);
}

TEST(CleanTargets, ASecondCleanupOfEveryRealFileRemovesNoSpikeAndFillsNothing) {
  MOCAP_NEED_CAPTURE_DATA();
  for (const std::string& path : CaptureTakes()) {
    SCOPED_TRACE(path);
    Result<TakeRead> read = ReadTake(path);
    ASSERT_TRUE(read.ok()) << read.status().ToString();
    Result<CleanResult> once = CleanTake(read->take);
    ASSERT_TRUE(once.ok()) << once.status().ToString();
    Result<CleanResult> twice = CleanTake(once->take);
    ASSERT_TRUE(twice.ok()) << twice.status().ToString();
    EXPECT_EQ(twice->report.outliers, 0);
    EXPECT_EQ(twice->report.frames_filled, 0);
    for (size_t k = 0; k < twice->report.markers.size(); ++k) {
      const MarkerCleanReport& m = twice->report.markers[k];
      if (!m.fitted) continue;
      EXPECT_LE(m.max_change_mm, m.tolerance_mm + 1e-9) << m.name;
    }
  }
}

}  // namespace
}  // namespace mocap::testing
