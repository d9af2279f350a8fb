// The spatial tools on seeded random motions: the goal holds, the path and the motion
// outside the range are unchanged, Q stays C1, the duration or the speed is kept, and
// `reach` picks temporal or spatial translation by the target's distance from the path.
#include "mocap/edit/path_edit.h"

#include <gtest/gtest.h>

#include <random>

#include "options_check.h"
#include "random_motion.h"

namespace mocap {
namespace {

using testing::Ok;
using testing::RandomMotion;

TEST(SpatialTranslate, MovesTheObjectExactlyAndKeepsWhatItShould) {
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const Motion m = RandomMotion(seed);
    const TimeRange r{3.0, 6.0};
    const double t = 4.4;
    const Eigen::Vector3d delta(12.0, -30.0, 8.0);
    for (Keep keep : {Keep::kDuration, Keep::kVelocity}) {
      for (Continuity c : {Continuity::kC1, Continuity::kC2}) {
        SCOPED_TRACE(::testing::Message() << "seed " << seed << " keep " << static_cast<int>(keep)
                                          << " C" << (c == Continuity::kC2 ? 2 : 1));
        EditOptions o;
        o.continuity = c;
        const Motion e = Ok(SpatialTranslate(m, t, delta, r, keep, o));
        EXPECT_LT((e.Position(t) - (m.Position(t) + delta)).norm(), 1e-6);
        // Before the range nothing moves; after it, the same positions (later by the change
        // of duration when the speed is kept).
        const double dt = e.EndTime() - m.EndTime();
        if (keep == Keep::kDuration) EXPECT_EQ(dt, 0.0);
        if (keep == Keep::kVelocity) EXPECT_GT(std::abs(dt), 1e-6);
        for (double u = 0.0; u < r.start_s; u += 0.25)
          EXPECT_LT((e.Position(u) - m.Position(u)).norm(), 1e-6) << u;
        for (double u = r.end_s + 0.01; u < 10.0; u += 0.25)
          EXPECT_LT((e.Position(u + dt) - m.Position(u)).norm(), 1e-6) << u;
        EXPECT_LT(e.path().curve().ContinuityJumps().second, 1e-6);
        for (int k = 0; k < e.graph().curve().SegmentCount(); ++k)
          ASSERT_TRUE(IsNonDecreasing(e.graph().curve().segment(k)));
        // The opposite move brings the object back at t; keeping the duration (the object
        // keeps its schedule along the path), it restores the whole motion.
        const TimeRange back_range{r.start_s, keep == Keep::kDuration ? r.end_s : r.end_s + dt};
        const Motion back = Ok(SpatialTranslate(e, t, -delta, back_range, keep, o));
        EXPECT_LT((back.Position(t) - m.Position(t)).norm(), 1e-6);
        if (keep == Keep::kDuration) {
          double worst_p = 0, worst_s = 0;
          for (double x = 0.0; x <= 10.0; x += 1.0 / 480) {
            worst_p = std::max(worst_p, (back.Position(x) - m.Position(x)).norm());
            worst_s = std::max(worst_s, std::abs(back.graph().Distance(x) - m.graph().Distance(x)));
          }
          EXPECT_LT(worst_p, 1e-9);
          EXPECT_LT(worst_s, 1e-9);
          // And on the way, the schedule: every time of the range at the same parameter.
          for (double x = r.start_s; x <= r.end_s; x += 0.01) {
            const double u_old = m.path().arc_length().ToCurveParameter(m.PathParameter(x));
            const double u_new = e.path().arc_length().ToCurveParameter(e.PathParameter(x));
            EXPECT_NEAR(u_new, u_old, 1e-6) << x;
          }
          for (double end : {r.start_s, r.end_s}) {
            EXPECT_NEAR(e.graph().Velocity(end + 1e-9), e.graph().Velocity(end - 1e-9), 1e-4)
                << "S' at " << end;
            if (c == Continuity::kC2) {
              const PiecewiseBezier1& g = e.graph().curve();
              EXPECT_NEAR(g.SecondDerivative(end + 1e-9), g.SecondDerivative(end - 1e-9), 1e-4)
                  << "S'' at " << end;
            }
          }
        }
      }
    }
  }
}

// A drag prepares once and applies many deltas: each application is exactly the one-shot
// edit, bit for bit, and the preparation is not changed by being applied.
TEST(SpatialTranslation, PreparedOnceAppliesExactlyAsTheOneShotEdit) {
  const Motion m = RandomMotion(7);
  const TimeRange r{3.0, 6.0};
  const double t = 4.4;
  for (Keep keep : {Keep::kDuration, Keep::kVelocity}) {
    const SpatialTranslation prepared = Ok(SpatialTranslation::Prepare(m, t, r, keep));
    for (double d : {5.0, -12.0, 20.0, 5.0}) {
      const Eigen::Vector3d delta(d, 0.5 * d, -0.25 * d);
      const Motion a = Ok(prepared.Apply(delta));
      const Motion b = Ok(SpatialTranslate(m, t, delta, r, keep));
      ASSERT_EQ(a.path().curve().SegmentCount(), b.path().curve().SegmentCount());
      for (int k = 0; k < a.path().curve().SegmentCount(); ++k)
        EXPECT_EQ(a.path().curve().segment(k).b, b.path().curve().segment(k).b);
      EXPECT_EQ(a.path().curve().knots(), b.path().curve().knots());
      EXPECT_EQ(a.graph().curve().knots(), b.graph().curve().knots());
      for (int k = 0; k < a.graph().curve().SegmentCount(); ++k)
        EXPECT_EQ(a.graph().curve().segment(k).b, b.graph().curve().segment(k).b);
      EXPECT_LT((a.Position(t) - (m.Position(t) + delta)).norm(), 1e-6);
    }
  }
  EXPECT_FALSE(
      SpatialTranslation::Prepare(m, 7.0, r, Keep::kDuration).ok());        // t outside the range
  EXPECT_FALSE(SpatialTranslation().Apply(Eigen::Vector3d(1, 0, 0)).ok());  // never prepared
}

TEST(Reach, OnThePathMovesInTimeOffThePathMovesThePath) {
  const Motion m = RandomMotion(9);
  const TimeRange r{2.0, 6.0};
  const double t = 3.5;
  // On the path: 40 mm further along it.
  const Eigen::Vector3d ahead = m.path().PointAtDistance(m.graph().Distance(t) + 40.0);
  const Motion on = Ok(Reach(m, t, ahead, r, Keep::kDuration));
  EXPECT_LT((on.Position(t) - ahead).norm(), 1e-6);
  EXPECT_EQ(on.path().curve().SegmentCount(), m.path().curve().SegmentCount());  // the path is kept
  // Off the path: 25 mm above where the object is.
  const Eigen::Vector3d above = m.Position(t) + Eigen::Vector3d(0, 0, 25.0);
  const Motion off = Ok(Reach(m, t, above, r, Keep::kDuration));
  EXPECT_LT((off.Position(t) - above).norm(), 1e-6);
  EXPECT_GT(off.path().curve().SegmentCount(), m.path().curve().SegmentCount());
}

TEST(SpatialTranslate, RefusesARangeWhereTheObjectStandsStill) {
  MotionPath path{
      PiecewiseBezier3({Bezier3{{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(100, 0, 0),
                                 Eigen::Vector3d(200, 0, 0), Eigen::Vector3d(300, 0, 0)}}})};
  // At rest between 2 s and 6 s.
  const PiecewiseBezier1 s(
      {0.0, 2.0, 6.0, 8.0},
      {Bezier1{{0, 20, 40, 50}}, Bezier1{{50, 50, 50, 50}}, Bezier1{{50, 60, 80, 100}}});
  const Motion m = Motion::Create(path, MotionGraph::FromCurve(s).value()).value();
  const Result<Motion> e =
      SpatialTranslate(m, 4.0, Eigen::Vector3d(0, 10, 0), {3.0, 5.0}, Keep::kDuration);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("does not move"), std::string::npos) << e.status().message();
}

TEST(ReachOptionsTest, ValidateNamesTheFieldAndReachRefusesIt) {
  using O = ReachOptions;
  testing::ExpectEachRejectedByName<O>({
      {[](O* o) { o->on_path_mm = -1.0; }, "on_path_mm"},
      {[](O* o) { o->edit.shape.k = 2.0; }, "shape k"},
  });
  ReachOptions bad;
  bad.on_path_mm = -1.0;
  const Motion m = RandomMotion(9);
  const TimeRange r{2.0, 6.0};
  const double t = 3.5;
  EXPECT_EQ(Reach(m, t, m.Position(t), r, Keep::kDuration, bad).status().message(),
            "reach: on_path_mm must be a finite distance, >= 0");
}

}  // namespace
}  // namespace mocap
