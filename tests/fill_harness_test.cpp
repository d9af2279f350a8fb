// The gap-fill harness itself (fill_harness.h), not the cleanup's quality: on hand-made
// takes with exact tracks, the baselines are exact where they must be, the gap sites are
// where they may be and the same every run, and the scorer counts what it should.
#include "fill_harness.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace mocap::testing {
namespace {

constexpr double kRate = 100.0;
constexpr int64_t kFrames = 900;

Track MakeTrack(const std::string& name, Eigen::Vector3d (*f)(double)) {
  Track t;
  t.name = name;
  t.positions_mm.resize(kFrames, 3);
  for (int64_t i = 0; i < kFrames; ++i)
    t.positions_mm.row(i) = f(static_cast<double>(i) / kRate).transpose();
  return t;
}

Eigen::Vector3d Line(double t) { return {100 + 500 * t, 200 - 300 * t, 900 + 50 * t}; }
Eigen::Vector3d Parabola(double t) {
  return {-50 + 400 * t, 300 - 20 * t, 1000 + 600 * t - 400 * t * t};
}
Eigen::Vector3d Cubic(double t) {
  return {300 + 200 * t - 150 * t * t + 40 * t * t * t, -100 + 80 * t * t - 25 * t * t * t,
          700 - 90 * t + 12 * t * t * t};
}

// Four markers: a line, a parabola, a cubic, and a line with gaps of its own (so that
// sites must avoid them), one of them at the take's start.
Take MakeTake() {
  Take take;
  take.frame_rate_hz = kRate;
  take.tracks.push_back(MakeTrack("line", Line));
  take.tracks.push_back(MakeTrack("parabola", Parabola));
  take.tracks.push_back(MakeTrack("cubic", Cubic));
  Track holey = MakeTrack("holey", Line);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int64_t i : {0, 1, 2}) holey.positions_mm.row(i).setConstant(nan);
  for (int64_t i = 200; i < 230; ++i) holey.positions_mm.row(i).setConstant(nan);
  for (int64_t i = 500; i < 503; ++i) holey.positions_mm.row(i).setConstant(nan);
  take.tracks.push_back(holey);
  return take;
}

// A cleanup result that "fills" every site with the truth and reports it filled.
CleanResult PerfectCleanup(const Take& truth, const std::vector<GapSite>& sites) {
  CleanResult r;
  r.take = truth;
  for (const Track& t : truth.tracks) {
    MarkerCleanReport m;
    m.name = t.name;
    m.tolerance_mm = 1.0;
    m.fitted = true;
    r.report.markers.push_back(m);
  }
  for (const GapSite& s : sites)
    r.report.markers[static_cast<size_t>(s.track)].gaps_filled.push_back(s.rows);
  return r;
}

TEST(SplitMix64, MatchesTheReferenceSequence) {
  SplitMix64 rng(0);
  EXPECT_EQ(rng.Next(), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(rng.Next(), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(rng.Next(), 0x06C45D188009454Full);
}

TEST(SplitMix64, BelowStaysInRangeAndCoversIt) {
  SplitMix64 rng(42);
  std::vector<int> seen(7, 0);
  for (int i = 0; i < 7000; ++i) {
    const uint64_t x = rng.Below(7);
    ASSERT_LT(x, 7u);
    ++seen[x];
  }
  for (int c : seen) EXPECT_GT(c, 800);
  EXPECT_EQ(rng.Below(1), 0u);
}

TEST(Baselines, LinearFillIsExactOnAConstantSpeedLine) {
  const Take take = MakeTake();
  const Track& line = take.tracks[0];
  for (const FrameRange g : {FrameRange{100, 103}, FrameRange{300, 359}, FrameRange{10, 11}}) {
    const Take punched = PunchGaps(take, {{0, g, GapKind::kInterior}});
    const ErrorStats e = FillError(LinearFill(punched.tracks[0], g), line, g);
    ASSERT_TRUE(e.available());
    EXPECT_EQ(e.rows, g.size());
    EXPECT_LT(e.max_mm, 1e-9);
  }
}

TEST(Baselines, LocalCubicIsExactOnACubicInTimeAndLinearIsNot) {
  const Take take = MakeTake();
  for (int k : {1, 2}) {  // parabola, cubic
    SCOPED_TRACE(take.tracks[static_cast<size_t>(k)].name);
    for (const FrameRange g : {FrameRange{100, 103}, FrameRange{400, 459}}) {
      const Take punched = PunchGaps(take, {{k, g, GapKind::kInterior}});
      const Track& p = punched.tracks[static_cast<size_t>(k)];
      const ErrorStats cubic =
          FillError(LocalCubicFill(p, g, 4, 8), take.tracks[static_cast<size_t>(k)], g);
      ASSERT_TRUE(cubic.available());
      EXPECT_LT(cubic.max_mm, 1e-6);
      const ErrorStats linear = FillError(LinearFill(p, g), take.tracks[static_cast<size_t>(k)], g);
      ASSERT_TRUE(linear.available());
      if (g.size() >= 60) EXPECT_GT(linear.max_mm, 1.0);
    }
  }
}

TEST(Baselines, LocalCubicSkipsMissingNeighboursAndGivesUpWithoutEnough) {
  const Take take = MakeTake();
  const Track& cubic = take.tracks[2];
  // A neighbour missing on each side: the cubic reaches one frame further and stays exact.
  const FrameRange g{300, 311};
  Take punched = PunchGaps(take, {{2, g, GapKind::kInterior},
                                  {2, {297, 297}, GapKind::kInterior},
                                  {2, {313, 313}, GapKind::kInterior}});
  const ErrorStats e = FillError(LocalCubicFill(punched.tracks[2], g, 4, 8), cubic, g);
  ASSERT_TRUE(e.available());
  EXPECT_LT(e.max_mm, 1e-6);
  // The linear fill needs both direct neighbours; the cubic needs 4 valid frames within reach.
  Take bare = PunchGaps(take, {{2, {296, 299}, GapKind::kInterior}, {2, g, GapKind::kInterior}});
  EXPECT_FALSE(FillError(LocalCubicFill(bare.tracks[2], g, 4, 6), cubic, g).available());
  Take edge = PunchGaps(take, {{2, {0, 3}, GapKind::kTakeStart}});
  EXPECT_FALSE(FillError(LinearFill(edge.tracks[2], {0, 3}), cubic, {0, 3}).available());
  EXPECT_FALSE(FillError(LocalCubicFill(edge.tracks[2], {0, 3}, 4, 8), cubic, {0, 3}).available());
}

TEST(GapSites, LieInsideValidRunsNeverOverlapAndCoverEveryLength) {
  const Take take = MakeTake();
  FillHarnessOptions o;
  o.gaps_per_length = 2;
  const std::vector<GapSite> sites = ChooseGapSites(take, o);
  for (size_t k = 0; k < take.tracks.size(); ++k) {
    const Track& t = take.tracks[k];
    SCOPED_TRACE(t.name);
    const std::vector<FrameRange> runs = ValidRanges(t);
    std::vector<GapSite> mine;
    for (const GapSite& s : sites) {
      if (s.track == static_cast<int>(k)) mine.push_back(s);
    }
    std::map<int64_t, int> per_length;
    int starts = 0, ends = 0;
    for (const GapSite& s : mine) {
      // The gap and its margins (inner side only at a take end) lie inside one valid run.
      const int64_t lo = s.kind == GapKind::kTakeStart ? s.rows.first : s.rows.first - o.margin;
      const int64_t hi = s.kind == GapKind::kTakeEnd ? s.rows.last : s.rows.last + o.margin;
      bool inside = false;
      for (const FrameRange& r : runs) inside = inside || (r.first <= lo && hi <= r.last);
      EXPECT_TRUE(inside) << GapKindName(s.kind) << " " << s.rows.first << "-" << s.rows.last;
      if (s.kind == GapKind::kTakeStart) {
        EXPECT_EQ(s.rows.first, 0);
        ++starts;
      }
      if (s.kind == GapKind::kTakeEnd) {
        EXPECT_EQ(s.rows.last, kFrames - 1);
        ++ends;
      }
      if (s.kind == GapKind::kInterior) ++per_length[s.length()];
    }
    // The windows gap +- margin of one marker's sites are disjoint.
    for (size_t a = 0; a < mine.size(); ++a) {
      for (size_t b = a + 1; b < mine.size(); ++b) {
        const bool apart = mine[a].rows.last + o.margin < mine[b].rows.first - o.margin ||
                           mine[b].rows.last + o.margin < mine[a].rows.first - o.margin;
        EXPECT_TRUE(apart) << mine[a].rows.first << "-" << mine[a].rows.last << " and "
                           << mine[b].rows.first << "-" << mine[b].rows.last;
      }
    }
    for (int L : o.lengths) EXPECT_EQ(per_length[L], 2) << L;
    EXPECT_LE(starts, 1);
    EXPECT_EQ(ends, 1);
    EXPECT_EQ(starts, t.IsValid(0) ? 1 : 0);  // "holey" starts with a gap of its own
  }
}

TEST(GapSites, AreTheSameEveryRunAndFollowTheSeed) {
  const Take take = MakeTake();
  FillHarnessOptions o;
  const std::vector<GapSite> a = ChooseGapSites(take, o), b = ChooseGapSites(take, o);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].track, b[i].track);
    EXPECT_EQ(a[i].rows.first, b[i].rows.first);
    EXPECT_EQ(a[i].rows.last, b[i].rows.last);
    EXPECT_EQ(a[i].kind, b[i].kind);
  }
  o.seed += 1;
  const std::vector<GapSite> c = ChooseGapSites(take, o);
  bool differs = c.size() != a.size();
  for (size_t i = 0; i < std::min(a.size(), c.size()); ++i)
    differs = differs || a[i].rows.first != c[i].rows.first;
  EXPECT_TRUE(differs);
}

TEST(GapSites, ATrackTooShortGetsFewerSites) {
  Take take;
  take.frame_rate_hz = kRate;
  Track t = MakeTrack("short", Line);
  t.positions_mm.conservativeResize(40, 3);
  take.tracks.push_back(t);
  const std::vector<GapSite> sites = ChooseGapSites(take, {});
  for (const GapSite& s : sites) {
    if (s.kind == GapKind::kInterior) EXPECT_LE(s.length() + 16, 40);
  }
}

TEST(Punch, SetsExactlyTheSitesRowsToGaps) {
  Take take = MakeTake();
  take.tracks[0].residuals = Eigen::VectorXd::Constant(kFrames, 0.5);
  const std::vector<GapSite> sites = ChooseGapSites(take, {});
  const Take punched = PunchGaps(take, sites);
  for (size_t k = 0; k < take.tracks.size(); ++k) {
    std::vector<char> in_site(kFrames, 0);
    for (const GapSite& s : sites) {
      if (s.track != static_cast<int>(k)) continue;
      for (int64_t i = s.rows.first; i <= s.rows.last; ++i) in_site[static_cast<size_t>(i)] = 1;
    }
    for (int64_t i = 0; i < kFrames; ++i) {
      if (in_site[static_cast<size_t>(i)]) {
        EXPECT_FALSE(punched.tracks[k].IsValid(i));
        if (k == 0) EXPECT_LT(punched.tracks[k].residuals[i], 0.0);
      } else if (take.tracks[k].IsValid(i)) {
        EXPECT_EQ(punched.tracks[k].positions_mm.row(i), take.tracks[k].positions_mm.row(i));
      }
    }
  }
}

TEST(Scorer, CountsUnfilledGapsAndScoresPerfectFillsAsZero) {
  const Take take = MakeTake();
  FillHarnessOptions o;
  const std::vector<GapSite> sites = ChooseGapSites(take, o);
  const Take punched = PunchGaps(take, sites);
  CleanResult perfect = PerfectCleanup(take, sites);
  // One interior site reported but left NaN, one not reported at all: both unfilled.
  constexpr size_t kNone = std::numeric_limits<size_t>::max();
  size_t nan_site = kNone, unreported = kNone;
  for (size_t i = 0; i < sites.size(); ++i) {
    if (sites[i].kind != GapKind::kInterior) continue;
    if (sites[i].track == 0 && nan_site == kNone) nan_site = i;
    if (sites[i].track == 1 && unreported == kNone) unreported = i;
  }
  ASSERT_NE(nan_site, kNone);
  ASSERT_NE(unreported, kNone);
  perfect.take.tracks[0]
      .positions_mm.row(sites[nan_site].rows.first)
      .setConstant(std::numeric_limits<double>::quiet_NaN());
  auto& filled1 = perfect.report.markers[1].gaps_filled;
  filled1.erase(
      std::remove_if(filled1.begin(), filled1.end(),
                     [&](const FrameRange& r) { return r.first == sites[unreported].rows.first; }),
      filled1.end());

  const std::vector<GapScore> scores = ScoreFills(take, punched, sites, perfect, o);
  ASSERT_EQ(scores.size(), sites.size());
  int64_t unfilled = 0;
  for (size_t i = 0; i < scores.size(); ++i) {
    const GapScore& s = scores[i];
    EXPECT_EQ(s.filled, i != nan_site && i != unreported) << i;
    unfilled += s.filled ? 0 : 1;
    if (s.filled) {
      EXPECT_EQ(s.ours.rows, s.site.length());
      EXPECT_EQ(s.ours.max_mm, 0.0);
    } else {
      EXPECT_FALSE(s.ours.available());
    }
    EXPECT_EQ(s.linear.available(), s.site.kind == GapKind::kInterior);
    EXPECT_EQ(s.cubic.available(), s.site.kind == GapKind::kInterior);
    if (s.site.kind == GapKind::kInterior && s.marker == "line") EXPECT_LT(s.linear.max_mm, 1e-9);
    if (s.site.kind == GapKind::kInterior && s.marker != "holey") EXPECT_LT(s.cubic.max_mm, 1e-6);
  }
  EXPECT_EQ(unfilled, 2);
  int64_t gaps = 0, filled = 0;
  for (const FillSummary& f : Summarize(scores)) {
    gaps += f.gaps;
    filled += f.filled;
    EXPECT_EQ(f.worse_than_linear, 0);
    EXPECT_EQ(f.moves_over_tolerance, 0);
  }
  EXPECT_EQ(gaps, static_cast<int64_t>(sites.size()));
  EXPECT_EQ(filled, gaps - 2);

  // Nothing filled at all (the punched take handed back): every gap counted unfilled.
  CleanResult none = PerfectCleanup(take, {});
  none.take = punched;
  for (const GapScore& s : ScoreFills(take, punched, sites, none, o)) EXPECT_FALSE(s.filled);
}

TEST(Scorer, MeasuresTheLargestMoveNextToAGapAgainstTheTolerance) {
  const Take take = MakeTake();
  FillHarnessOptions o;
  const std::vector<GapSite> sites = {{2, {300, 329}, GapKind::kInterior}};
  const Take punched = PunchGaps(take, sites);
  CleanResult r = PerfectCleanup(take, sites);
  r.take.tracks[2].positions_mm(292, 1) += 5.0;   // 8 frames before: inside the margin
  r.take.tracks[2].positions_mm(291, 1) += 50.0;  // 9 frames before: outside
  r.take.tracks[2].positions_mm(335, 0) -= 3.0;
  r.take.tracks[2].positions_mm(315, 0) += 2.0;  // inside the fill: its error, not a move
  r.report.markers[2].outliers = {292};
  const std::vector<GapScore> scores = ScoreFills(take, punched, sites, r, o);
  ASSERT_EQ(scores.size(), 1u);
  EXPECT_DOUBLE_EQ(scores[0].neighbour_move_mm, 5.0);
  EXPECT_EQ(scores[0].neighbour_move_row, 292);
  EXPECT_TRUE(scores[0].neighbour_move_is_outlier);
  EXPECT_DOUBLE_EQ(scores[0].ours.max_mm, 2.0);
  const std::vector<FillSummary> f = Summarize(scores);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].moves_over_tolerance, 1);
  EXPECT_DOUBLE_EQ(f[0].max_move_over_tolerance_mm, 4.0);
  EXPECT_DOUBLE_EQ(f[0].max_neighbour_move_mm, 5.0);
  // 2 mm at one row: worse than the (exact) local cubic, not worse than the linear fill by
  // more than 1 mm (the linear fill misses a cubic by far more).
  EXPECT_EQ(f[0].worse_than_cubic, 1);
  EXPECT_EQ(f[0].worse_than_linear, 0);
}

TEST(CleanOptions, MaxGapCoversTheLongestLengthAtTheTakesRate) {
  Take take;
  take.frame_rate_hz = 100.0;
  const CleanOptions slow = FillCleanOptions(take, {});
  EXPECT_GE(std::floor(slow.fit.max_gap_s * 100.0 + 1e-9), 61.0);
  take.frame_rate_hz = 250.0;
  EXPECT_DOUBLE_EQ(FillCleanOptions(take, {}).fit.max_gap_s, CleanOptions{}.fit.max_gap_s);
}

TEST(RigidPartners, FindsAPairAtAFixedDistanceOnly) {
  Take take = MakeTake();
  Track partner = MakeTrack("partner", Line);
  partner.positions_mm.rowwise() += Eigen::RowVector3d(0, 80, 0);
  take.tracks.push_back(partner);
  const std::vector<bool> p = RigidPartners(take);
  ASSERT_EQ(p.size(), 5u);
  // line, holey and partner move together, 80 mm apart (line and holey coincide: one marker
  // written twice, not partners by themselves); the parabola and the cubic have none.
  EXPECT_TRUE(p[0]);
  EXPECT_FALSE(p[1]);
  EXPECT_FALSE(p[2]);
  EXPECT_TRUE(p[3]);
  EXPECT_TRUE(p[4]);
}

// End to end through the real cleanup: every site is scored once and counted filled or not.
TEST(RunFillHarness, ScoresEverySiteOfARealCleanup) {
  const Take take = MakeTake();
  Result<FillRun> run = RunFillHarness(take);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  ASSERT_EQ(run->scores.size(), run->sites.size());
  EXPECT_EQ(run->sites.size(), ChooseGapSites(take, {}).size());
  int64_t gaps = 0;
  for (const FillSummary& f : Summarize(run->scores)) {
    gaps += f.gaps;
    EXPECT_LE(f.filled, f.gaps);
  }
  EXPECT_EQ(gaps, static_cast<int64_t>(run->sites.size()));
}

}  // namespace
}  // namespace mocap::testing
