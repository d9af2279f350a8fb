// FindSpikes (mocap/fit/fit.h): what a spike is and what it is not, on hand-made tracks and
// on the real capture files (spikes punched into valid stretches, the originals kept).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "capture_data.h"
#include "fill_harness.h"
#include "mocap/fit/fit.h"
#include "mocap/fit/noise.h"
#include "mocap/io/take_file.h"
#include "portable_random.h"

namespace mocap::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A walk-like motion: 1 m/s forward, a 40 mm bob, 2 mm sway, with seeded noise of sigma per
// axis.
Track Walk(int64_t frames, double rate_hz, double sigma_mm, unsigned seed) {
  std::mt19937_64 rng(seed);
  ::mocap::testing::PortableNormal noise(0.0, sigma_mm);
  Track t;
  t.name = "WALK";
  t.positions_mm.resize(frames, 3);
  for (int64_t i = 0; i < frames; ++i) {
    const double s = static_cast<double>(i) / rate_hz;
    t.positions_mm.row(i) << 1000.0 * s + noise(rng), 2.0 * std::sin(2 * kPi * s) + noise(rng),
        900.0 + 40.0 * std::sin(4 * kPi * s) + noise(rng);
  }
  return t;
}

std::set<int64_t> Spikes(const Track& t, const FitOptions& o = {}) {
  const SpikeSearch s = FindSpikes(t, o);
  return {s.outliers.begin(), s.outliers.end()};
}

TEST(FindSpikes, TheOnsetOfAFastMoveAtALowRateIsNoSpike) {
  // At rest, then 300 mm in 8 frames along a minimum-jerk profile (10u^3 - 15u^4 + 6u^5,
  // the shape of a human reach; up to 70 mm a frame), then at rest: a dancer's hand at
  // 60 Hz, as in c3dorg_s13_Dance.c3d. The local quadratic misses the samples of the move by
  // several mm, past every threshold; but their neighbours miss their own quadratic as
  // badly, so the quadratic is the wrong model there, and no sample is a spike.
  Track t;
  t.name = "HAND";
  t.positions_mm = Eigen::MatrixX3d::Zero(60, 3);
  std::mt19937_64 rng(3);
  ::mocap::testing::PortableNormal noise(0.0, 0.1);
  for (int64_t i = 0; i < 60; ++i) {
    const double u = std::clamp((static_cast<double>(i) - 20.0) / 8.0, 0.0, 1.0);
    const double reach = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
    t.positions_mm.row(i) << 1200.0 + noise(rng), -260.0 - 300.0 * reach + noise(rng),
        90.0 + noise(rng);
  }
  for (int64_t r : Spikes(t)) ADD_FAILURE() << "row " << r << " taken for a spike";
}

TEST(FindSpikes, ASpikeIsItsOwnRowAndNotTheNeighboursItPulls) {
  Track t = Walk(600, 120.0, 0.2, 1);
  t.positions_mm(200, 2) += 1e9;  // pulls its neighbours' quadratics by up to 1e9 mm too
  t.positions_mm(400, 0) += 25.0;
  EXPECT_EQ(Spikes(t), (std::set<int64_t>{200, 400}));
}

TEST(FindSpikes, BothRowsOfATwoRowGlitch) {
  Track t = Walk(600, 120.0, 0.2, 2);
  t.positions_mm.row(300) += Eigen::RowVector3d(15.0, -10.0, 5.0);
  t.positions_mm.row(301) += Eigen::RowVector3d(14.0, -11.0, 6.0);
  EXPECT_EQ(Spikes(t), (std::set<int64_t>{300, 301}));
}

TEST(FindSpikes, ARunOfRowsIsASpikeUpToMaxSpikeRows) {
  Track t = Walk(600, 120.0, 0.2, 4);
  for (int64_t i = 300; i < 303; ++i) t.positions_mm(i, 1) += 30.0;  // three rows off together
  EXPECT_EQ(Spikes(t), (std::set<int64_t>{300, 301, 302}));
  FitOptions shorter;
  shorter.max_spike_rows = 2;
  EXPECT_TRUE(Spikes(t, shorter).empty());
}

// A cleanup's output is a fit: smooth, its noise far below the capture's. A track that
// records the capture's sigma is judged by it: the same noise, tolerance and threshold as
// the capture had, and a sample that a cleanup may have moved by its tolerance is no spike.
TEST(FindSpikes, ATrackRecordingItsCaptureSigmaIsJudgedByIt) {
  const Track capture = Walk(1200, 120.0, 0.5, 5);
  Track smooth = Walk(1200, 120.0, 0.0, 5);
  const SpikeSearch raw = FindSpikes(smooth);
  EXPECT_LT(raw.noise.sigma_mm, 0.05);
  smooth.capture_sigma_mm = FindSpikes(capture).noise.sigma_mm;
  const SpikeSearch judged = FindSpikes(smooth);
  EXPECT_EQ(judged.noise.sigma_mm, smooth.capture_sigma_mm);
  EXPECT_DOUBLE_EQ(judged.tolerance_mm, AutomaticTolerance(smooth.capture_sigma_mm, 1200));
  EXPECT_DOUBLE_EQ(judged.tolerance_mm, FindSpikes(capture).tolerance_mm);
  // A bump of three tolerances on one row stands out of the smooth track, and is a spike
  // without the capture's sigma; with it, it is what a cleanup of a glitch within the
  // threshold leaves, and it stays.
  Track bumped = smooth;
  bumped.positions_mm(600, 1) += 3.0 * judged.tolerance_mm;
  EXPECT_TRUE(Spikes(bumped).empty());
  bumped.capture_sigma_mm = 0.0;
  EXPECT_EQ(Spikes(bumped), (std::set<int64_t>{600}));
  // A real spike still is one.
  bumped.capture_sigma_mm = smooth.capture_sigma_mm;
  bumped.positions_mm(900, 0) += 40.0;
  EXPECT_EQ(Spikes(bumped), (std::set<int64_t>{900}));
}

// On every real file: single-row spikes of 2 to 10 thresholds (at least 5 mm), in random
// directions, punched into valid stretches at least 25 rows apart. The detector finds at
// least 90 % of them, and flags few rows besides (the spikes' neighbours, pulled along, are
// not spikes). Also, what it flags on the files as they are is few.
TEST(FindSpikes, FindsSpikesPunchedIntoEveryRealFileAndLittleElse) {
  MOCAP_NEED_CAPTURE_DATA();
  std::mt19937_64 rng(7);
  int64_t samples = 0, flagged = 0, punched = 0, found = 0, collateral = 0;
  for (const std::string& path : CaptureTakeFiles(CaptureDir())) {
    Result<TakeRead> read = ReadTake(path);
    ASSERT_TRUE(read.ok()) << read.status().ToString();
    for (const Track& original : read->take.tracks) {
      if (!original.IsMarker() || original.ValidCount() < 50) continue;
      const SpikeSearch before = FindSpikes(original);
      const std::set<int64_t> already(before.outliers.begin(), before.outliers.end());
      samples += original.ValidCount();
      flagged += static_cast<int64_t>(already.size());
      Track t = original;
      std::set<int64_t> mine;
      for (int64_t r = 10 + static_cast<int64_t>(rng() % 20); r + 10 < t.FrameCount();
           r += 25 + static_cast<int64_t>(rng() % 20)) {
        bool clear = true;
        for (int64_t k = r - 4; k <= r + 4 && clear; ++k)
          clear = t.IsValid(k) && already.count(k) == 0;
        if (!clear) continue;
        ::mocap::testing::PortableNormal g(0.0, 1.0);
        const Eigen::Vector3d dir = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
        const double size = std::max(2.0 * before.threshold_mm, 5.0) *
                            (1.0 + 4.0 * ::mocap::testing::PortableUniform()(rng));
        t.positions_mm.row(r) += size * dir.transpose();
        mine.insert(r);
      }
      const SpikeSearch after = FindSpikes(t);
      for (int64_t r : after.outliers) {
        if (mine.count(r)) {
          ++found;
        } else if (already.count(r) == 0) {
          ++collateral;
        }
      }
      punched += static_cast<int64_t>(mine.size());
    }
  }
  std::printf(
      "real files: %lld of %lld punched spikes found (%.1f %%), %lld other rows flagged with them; "
      "%lld of %lld samples flagged as they are\n",
      static_cast<long long>(found), static_cast<long long>(punched),
      100.0 * static_cast<double>(found) / static_cast<double>(punched),
      static_cast<long long>(collateral), static_cast<long long>(flagged),
      static_cast<long long>(samples));
  ASSERT_GT(punched, 5000);
  EXPECT_GE(static_cast<double>(found), 0.9 * static_cast<double>(punched));
  EXPECT_LE(static_cast<double>(collateral), 0.03 * static_cast<double>(punched));
  EXPECT_LE(static_cast<double>(flagged), 1e-3 * static_cast<double>(samples));
}

}  // namespace
}  // namespace mocap::testing
