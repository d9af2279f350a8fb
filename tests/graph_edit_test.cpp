// The timing tools on seeded random motions and on fitted tracks: the goal holds, nothing
// outside the range changes (later motion shifted exactly where the duration changes), the
// range ends keep their continuity, the path is kept, S never decreases (a refused edit
// names the allowed interval), and the opposite edit restores the original.
#include "mocap/edit/graph_edit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "capture_data.h"
#include "mocap/fit/fit.h"
#include "mocap/io/csv.h"
#include "mocap/io/take_file.h"
#include "options_check.h"
#include "random_motion.h"

namespace mocap {
namespace {

using testing::Ok;
using testing::RandomMotion;

double MaxDifference(const MotionGraph& a, const MotionGraph& b, double t0, double t1,
                     double shift_b = 0.0) {
  double worst = 0;
  for (int i = 0; i <= 2000; ++i) {
    const double t = t0 + (t1 - t0) * i / 2000.0;
    worst = std::max(worst, std::abs(a.Distance(t) - b.Distance(t + shift_b)));
  }
  return worst;
}

// Jumps of S' and S'' at time t (one-sided, from just the curve's segments around t).
std::pair<double, double> Jumps(const MotionGraph& g, double t) {
  const double h = 1e-7;
  const double v = std::abs(g.Velocity(t + h) - g.Velocity(t - h));
  const double a = std::abs(g.Acceleration(t + h) - g.Acceleration(t - h));
  return {v, a};
}

TEST(TemporalTranslate, MeetsTheGoalAndChangesNothingOutside) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const Motion m = RandomMotion(seed);
    const TimeRange r{3.0, 6.5};
    for (Continuity c : {Continuity::kC1, Continuity::kC2}) {
      EditOptions o;
      o.continuity = c;
      const double t = 4.2, delta = 35.0;
      const Motion e = Ok(TemporalTranslate(m, t, delta, r, o));
      const Eigen::Vector3d goal = m.path().PointAtDistance(m.graph().Distance(t) + delta);
      EXPECT_LT((e.Position(t) - goal).norm(), 1e-6) << seed;
      EXPECT_LT(MaxDifference(m.graph(), e.graph(), 0.0, r.start_s), 1e-12);
      EXPECT_LT(MaxDifference(m.graph(), e.graph(), r.end_s, 10.0), 1e-12);
      for (double end : {r.start_s, r.end_s}) {
        const auto [v, a] = Jumps(e.graph(), end);
        EXPECT_LT(v, 1e-4) << "S' at " << end;  // the finite step's own change is ~1e-5
        if (c == Continuity::kC2) EXPECT_LT(a, 1e-3) << "S'' at " << end;
      }
      EXPECT_EQ(&e.path(), &m.path());  // the very same path: shared, not copied
      EXPECT_EQ(e.path().curve().segments().size(), m.path().curve().segments().size());
      // The opposite edit restores the original.
      const Motion back = Ok(TemporalTranslate(e, t, -delta, r, o));
      EXPECT_LT(MaxDifference(m.graph(), back.graph(), 0.0, 10.0), 1e-9);
    }
  }
}

TEST(TemporalTranslate, RefusesRunningBackwardsAndNamesTheAllowedInterval) {
  const Motion m = RandomMotion(7);
  const TimeRange r{3.0, 5.0};
  const Result<Motion> e = TemporalTranslate(m, 4.0, 5000.0, r);
  ASSERT_FALSE(e.ok());
  const std::string message = e.status().message();
  EXPECT_NE(message.find("delta_mm = 5000"), std::string::npos) << message;
  const size_t at = message.find("allowed: [");
  ASSERT_NE(at, std::string::npos) << message;
  double lo = 0, hi = 0;
  ASSERT_EQ(std::sscanf(message.c_str() + at, "allowed: [%lf, %lf]", &lo, &hi), 2) << message;
  EXPECT_LT(lo, 0.0);
  EXPECT_GT(hi, 0.0);
  EXPECT_TRUE(TemporalTranslate(m, 4.0, hi * 0.999, r).ok());
  EXPECT_FALSE(TemporalTranslate(m, 4.0, hi * 1.001, r).ok());
  EXPECT_TRUE(TemporalTranslate(m, 4.0, lo * 0.999, r).ok());
  EXPECT_FALSE(TemporalTranslate(m, 4.0, lo * 1.001, r).ok());
  // Clamped: applied at the bound, so the graph is monotone and the object moved by ~hi.
  EditOptions clamp;
  clamp.clamp = true;
  const Motion c = Ok(TemporalTranslate(m, 4.0, 5000.0, r, clamp));
  EXPECT_NEAR(c.graph().Distance(4.0) - m.graph().Distance(4.0), hi, 1e-6 * std::abs(hi));
  // Bad ranges and times name what is wrong.
  EXPECT_NE(TemporalTranslate(m, 4.0, 1.0, {5.0, 3.0}).status().message().find("is empty"),
            std::string::npos);
  EXPECT_NE(TemporalTranslate(m, 4.0, 1.0, {-1.0, 5.0}).status().message().find("time span"),
            std::string::npos);
  EXPECT_NE(TemporalTranslate(m, 6.0, 1.0, r).status().message().find("inside range_s"),
            std::string::npos);
}

TEST(ChangeVelocity, ChangesTheSpeedAndKeepsPositionAndDuration) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const Motion m = RandomMotion(seed);
    const TimeRange r{2.0, 7.0};
    const double t = 5.1, dv = 40.0;
    const Motion e = Ok(ChangeVelocity(m, t, dv, r));
    EXPECT_NEAR(e.graph().Velocity(t), m.graph().Velocity(t) + dv, 1e-6);
    EXPECT_NEAR(e.graph().Distance(t), m.graph().Distance(t), 1e-9);
    EXPECT_LT((e.Position(t) - m.Position(t)).norm(), 1e-6);
    EXPECT_EQ(e.EndTime(), m.EndTime());
    EXPECT_LT(MaxDifference(m.graph(), e.graph(), 0.0, r.start_s), 1e-12);
    EXPECT_LT(MaxDifference(m.graph(), e.graph(), r.end_s, 10.0), 1e-12);
    const Motion back = Ok(ChangeVelocity(e, t, -dv, r));
    EXPECT_LT(MaxDifference(m.graph(), back.graph(), 0.0, 10.0), 1e-9);
  }
}

TEST(TimeScale, StretchesTheRangeAndShiftsLaterMotionExactly) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const Motion m = RandomMotion(seed);
    const TimeRange r{2.5, 6.0};
    for (Continuity c : {Continuity::kC1, Continuity::kC2}) {
      for (double factor : {1.6, 0.7}) {
        EditOptions o;
        o.continuity = c;
        const Motion e = Ok(TimeScale(m, r, factor, o));
        const double dt = (factor - 1.0) * r.Width();
        EXPECT_NEAR(e.EndTime(), m.EndTime() + dt, 1e-12);
        EXPECT_LT(MaxDifference(m.graph(), e.graph(), 0.0, r.start_s), 1e-12);
        EXPECT_LT(MaxDifference(m.graph(), e.graph(), r.end_s, 10.0, dt), 1e-9);
        EXPECT_NEAR(e.graph().Distance(r.start_s + factor * r.Width()), m.graph().Distance(r.end_s),
                    1e-9);
        for (double end : {r.start_s, r.start_s + factor * r.Width()}) {
          const auto [v, a] = Jumps(e.graph(), end);
          EXPECT_LT(v, 1e-4) << "S' at " << end;
          if (c == Continuity::kC2) EXPECT_LT(a, 1e-3) << "S'' at " << end;
        }
        // Back with the inverse factor over the new range.
        const Motion back =
            Ok(TimeScale(e, {r.start_s, r.start_s + factor * r.Width()}, 1.0 / factor, o));
        EXPECT_NEAR(back.EndTime(), m.EndTime(), 1e-12);
        EXPECT_LT(MaxDifference(m.graph(), back.graph(), 0.0, 10.0), 1e-9) << seed << " " << factor;
      }
    }
  }
}

TEST(ArcLengthScale, ScalesTheDistanceKeepsTheDurationAndStaysOnThePath) {
  const Motion m = RandomMotion(3);
  const TimeRange r{2.0, 4.0};
  const double before = m.graph().Distance(r.end_s) - m.graph().Distance(r.start_s);
  const Motion e = Ok(ArcLengthScale(m, r, 1.3, {}));
  EXPECT_NEAR(e.graph().Distance(r.end_s) - e.graph().Distance(r.start_s), 1.3 * before, 1e-9);
  EXPECT_EQ(e.EndTime(), m.EndTime());
  EXPECT_LT(MaxDifference(m.graph(), e.graph(), 0.0, r.start_s), 1e-12);
  for (double t = r.end_s; t <= 9.0; t += 0.5)
    EXPECT_NEAR(e.graph().Distance(t), m.graph().Distance(t) + 0.3 * before, 1e-9);
  // Past the end of the path: refused, with the largest factor that fits.
  const Result<Motion> far = ArcLengthScale(m, r, 50.0, {});
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.status().message().find("allowed: ["), std::string::npos) << far.status().message();
  const Motion back = Ok(ArcLengthScale(e, r, 1.0 / 1.3, {}));
  EXPECT_LT(MaxDifference(m.graph(), back.graph(), 0.0, 10.0), 1e-9);
}

TEST(TimeArcLengthScale, KeepsTheSpeedWhileDistanceAndDurationGrow) {
  const Motion m = RandomMotion(4);
  const TimeRange r{1.0, 3.0};
  const double f = 1.25;
  const Motion e = Ok(TimeArcLengthScale(m, r, f, {}));
  for (double t = r.start_s + 0.05; t < r.end_s; t += 0.1) {
    EXPECT_NEAR(e.graph().Velocity(r.start_s + f * (t - r.start_s)), m.graph().Velocity(t), 1e-6)
        << t;
  }
  EXPECT_NEAR(e.EndTime(), m.EndTime() + (f - 1) * r.Width(), 1e-12);
  const Motion back =
      Ok(TimeArcLengthScale(e, {r.start_s, r.start_s + f * r.Width()}, 1.0 / f, {}));
  EXPECT_LT(MaxDifference(m.graph(), back.graph(), 0.0, 10.0), 1e-9);
}

TEST(DisplaceSampled, AgreesWithTheExactBezierMethod) {
  const Motion m = RandomMotion(5);
  const TimeRange r{3.0, 6.0};
  const double t = 4.0, delta = 25.0;
  const Motion exact = Ok(TemporalTranslate(m, t, delta, r));
  const PiecewiseBezier1 f = PositionalDisplacement((t - r.start_s) / r.Width()).value();
  const FrameTimes frames{0.0, 120.0, 1201};
  const MotionGraph sampled = Ok(DisplaceSampled(m.graph(), f, delta, r, frames));
  double at_frames = 0, between = 0;
  for (int64_t i = 0; i < frames.count; ++i) {
    at_frames = std::max(at_frames, std::abs(sampled.Distance(frames.Time(i)) -
                                             exact.graph().Distance(frames.Time(i))));
    if (i + 1 < frames.count) {
      const double mid = frames.Time(i) + 0.5 / 120.0;
      between = std::max(between, std::abs(sampled.Distance(mid) - exact.graph().Distance(mid)));
    }
  }
  EXPECT_LT(at_frames, 1e-9);
  EXPECT_LT(between, 1e-3);  // the sampled graph interpolates between frames
}

TEST(GraphEditsOnFittedTracks, GoalsAndReversalsHoldOnTheSampleTakeAndRealFiles) {
  std::vector<std::pair<std::string, std::string>> tracks = {
      {MOCAP_SOURCE_DIR "/data/sample_take.csv", "LASI"}};
  if (std::filesystem::is_directory(testing::CaptureDir())) {
    tracks.push_back({testing::CapturePath("opensim_walking5.c3d"), ""});
  } else {
    // The sample take still runs; the real file's part is required under CI.
    ASSERT_FALSE(testing::CaptureDataRequired())
        << "the real capture files are missing: " << testing::CaptureDir();
    std::printf("graph_edit_test: no real capture files at %s; only the sample take is checked\n",
                testing::CaptureDir().c_str());
  }
  for (const auto& [file, name] : tracks) {
    SCOPED_TRACE(file);
    const Take take = ReadTake(file).value().take;
    const Track& track = name.empty() ? take.tracks[0] : *take.FindTrack(name);
    const TrackFit fit = FitTrack(track, take.frame_rate_hz, take.first_frame).value();
    const Motion& m = fit.pieces[0].motion;
    const TimeRange r{m.StartTime() + 0.3 * (m.EndTime() - m.StartTime()),
                      m.StartTime() + 0.6 * (m.EndTime() - m.StartTime())};
    const double t = 0.5 * (r.start_s + r.end_s);
    const Motion e = Ok(TemporalTranslate(m, t, 10.0, r));
    EXPECT_LT((e.Position(t) - m.path().PointAtDistance(m.graph().Distance(t) + 10.0)).norm(),
              1e-6);
    const Motion back = Ok(TemporalTranslate(e, t, -10.0, r));
    EXPECT_LT(MaxDifference(m.graph(), back.graph(), m.StartTime(), m.EndTime()), 1e-9);
    // 1.25: within what every one of these fits allows (a larger factor can make the blend
    // run S backwards where the marker nearly stops, which TimeScale refuses with the range).
    Result<Motion> slow = TimeScale(m, r, 1.25, {});
    ASSERT_TRUE(slow.ok()) << slow.status().ToString();
    const Motion undone =
        Ok(TimeScale(*slow, {r.start_s, r.start_s + 1.25 * r.Width()}, 1.0 / 1.25, {}));
    EXPECT_LT(MaxDifference(m.graph(), undone.graph(), m.StartTime(), m.EndTime()), 1e-9);
  }
}

// FNV-1a over the bits of a graph's knots and control points, and of a refusal's message.
uint64_t Digest(uint64_t h, const Result<Motion>& e) {
  auto mix = [&h](const void* data, size_t n) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  if (!e.ok()) {
    mix(e.status().message().data(), e.status().message().size());
    return h;
  }
  const PiecewiseBezier1& c = e->graph().curve();
  mix(c.knots().data(), c.knots().size() * sizeof(double));
  for (const Bezier1& seg : c.segments()) mix(seg.b.data(), sizeof(seg.b));
  return h;
}

// The Motion tools after they were split into S-level functions (TemporalTranslateGraph and
// the others, for rotation motions) give the very results they gave before: the digest of
// 160 edits (both continuities, clamped and refused ones with their messages) recorded from
// the code before the split.
TEST(GraphEditsBitForBit, TheSplitIntoGraphFunctionsChangesNoResult) {
  uint64_t h = 14695981039346656037ull;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const Motion m = RandomMotion(seed);
    const TimeRange r{2.5, 6.5};
    for (Continuity c : {Continuity::kC1, Continuity::kC2}) {
      for (bool clamp : {false, true}) {
        EditOptions o;
        o.continuity = c;
        o.clamp = clamp;
        h = Digest(h, TemporalTranslate(m, 4.1, 35.0, r, o));
        h = Digest(h, TemporalTranslate(m, 4.1, 5000.0, r, o));
        h = Digest(h, ChangeVelocity(m, 3.7, -20.0, r, o));
        h = Digest(h, ChangeVelocity(m, 3.7, 5000.0, r, o));
        h = Digest(h, TimeScale(m, r, 1.7, o));
        h = Digest(h, ArcLengthScale(m, r, 0.6, o));
        h = Digest(h, ArcLengthScale(m, r, 40.0, o));
        h = Digest(h, TimeArcLengthScale(m, r, 1.3, o));
      }
    }
  }
  // The graph functions are the Motion tools' S: equal bit for bit.
  const Motion m = RandomMotion(3);
  const TimeRange r{2.5, 6.5};
  const MotionGraph g =
      Ok(TemporalTranslateGraph(m.graph(), {m.path().Length(), "mm"}, 4.1, 35.0, r));
  EXPECT_EQ(Digest(1, Motion::Create(m.shared_path(), g)),
            Digest(1, TemporalTranslate(m, 4.1, 35.0, r)));
  const Result<MotionGraph> refused =
      TemporalTranslateGraph(m.graph(), {m.path().Length(), "deg"}, 4.1, 5000.0, r);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("delta_deg = 5000"), std::string::npos)
      << refused.status().message();
  // The digest was recorded from GCC's build (the Release build of scripts/test.sh); clang's
  // (the sanitizer build) rounds some of the same sums differently, so there only the
  // equality above is checked.
#if defined(__clang__)
  std::printf("the recorded digest is GCC's; this build's is %llx\n",
              static_cast<unsigned long long>(h));
#else
  EXPECT_EQ(h, 0x52770c4ef559cda9ull) << std::hex << h;
#endif
}

TEST(EditOptionsTest, ValidateNamesTheFieldAndEveryEditRefusesIt) {
  using O = EditOptions;
  testing::ExpectEachRejectedByName<O>({
      {[](O* o) { o->shape.k = 1.5; }, "shape k"},
      {[](O* o) { o->shape.b1 = -0.1; }, "shape b1"},
      {[](O* o) { o->shape.b2 = std::numeric_limits<double>::quiet_NaN(); }, "shape b2"},
      {[](O* o) { o->correction_k = 0.0; }, "correction_k"},
      {[](O* o) { o->correction_k = 0.6; }, "correction_k"},
      {[](O* o) { o->continuity = static_cast<Continuity>(7); }, "continuity"},
  });
  EditOptions bad;
  bad.correction_k = 0.7;
  const Motion m = RandomMotion(3);
  const TimeRange r{2.0, 6.0};
  EXPECT_EQ(TimeScale(m, r, 1.2, bad).status().message(),
            "time_scale: correction_k must lie in (0, 0.5], got 0.7");
  EXPECT_EQ(ArcLengthScale(m, r, 1.2, bad).status().message(),
            "arc_length_scale: correction_k must lie in (0, 0.5], got 0.7");
  EXPECT_EQ(TimeArcLengthScale(m, r, 1.2, bad).status().message(),
            "time_arc_length_scale: correction_k must lie in (0, 0.5], got 0.7");
  EXPECT_EQ(TemporalTranslate(m, 4.0, 10.0, r, bad).status().message(),
            "temporal_translate: correction_k must lie in (0, 0.5], got 0.7");
  EXPECT_EQ(ChangeVelocity(m, 4.0, 10.0, r, bad).status().message(),
            "velocity: correction_k must lie in (0, 0.5], got 0.7");
}

}  // namespace
}  // namespace mocap
