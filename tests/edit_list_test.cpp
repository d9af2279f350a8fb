// Edits on several markers: timing edits keep a rigid body rigid at every frame, a
// spatial move moves every named marker alike, later pieces follow a change of duration,
// and markers that cannot take the edit are named.
#include "mocap/edit/edit_list.h"

#include <gtest/gtest.h>

#include <string>

#include "mocap/edit/time_warp.h"
#include "mocap/motion/resample.h"

namespace mocap {
namespace {

// A curved path and a speed that varies: S a monotone cubic over [0, 10] s.
Motion Curved(const Eigen::Vector3d& offset, double t0 = 0.0, double t1 = 10.0) {
  std::vector<Bezier3> segments;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d a(200.0 * i, 80.0 * std::sin(i), 900.0), b(200.0 * (i + 1), 80.0 * std::sin(i + 1), 900.0);
    const Eigen::Vector3d ta(200.0, 80.0 * std::cos(i), 20.0), tb(200.0, 80.0 * std::cos(i + 1), 20.0);
    segments.push_back(Bezier3{{a + offset, a + offset + ta / 3, b + offset - tb / 3, b + offset}});
  }
  MotionPath path{PiecewiseBezier3(segments)};
  const double l = path.Length();
  const PiecewiseBezier1 s({t0, t1}, {Bezier1{{0.05 * l, 0.2 * l, 0.5 * l, 0.9 * l}}});
  return Motion::Create(std::move(path), MotionGraph::FromCurve(s.Refined({2.5, 5.0, 7.5})).value()).value();
}

double RigidError(const std::vector<MarkerMotions>& m, double distance, double start, double end) {
  const FrameTimes frames = FrameTimesWithin(start, end, 120.0);
  const Eigen::MatrixX3d a = Resample(m[0].pieces[0], frames), b = Resample(m[1].pieces[0], frames);
  double worst = 0;
  for (int64_t i = 0; i < frames.count; ++i) worst = std::max(worst, std::abs((a.row(i) - b.row(i)).norm() - distance));
  return worst;
}

TEST(ApplyEdit, TimingEditsKeepARigidPairRigidAtEveryFrame) {
  const Eigen::Vector3d offset(0, 240, 0);  // two markers of one rigid body
  for (EditOp op : {EditOp::kTemporalTranslate, EditOp::kVelocity, EditOp::kTimeScale}) {
    SCOPED_TRACE(EditOpName(op));
    std::vector<MarkerMotions> markers = {{"A", {Curved(Eigen::Vector3d::Zero())}}, {"B", {Curved(offset)}}};
    Edit e;
    e.op = op;
    e.markers = {"A", "B"};
    e.time_s = 4.0;
    e.range = {3.0, 6.0};
    e.delta_mm = 60.0;
    e.delta_mm_per_s = 50.0;
    e.factor = 1.4;
    std::vector<std::string> warnings;
    ASSERT_TRUE(ApplyEdit(e, 120.0, &markers, &warnings).ok());
    EXPECT_LT(RigidError(markers, 240.0, 0.0, markers[0].pieces[0].EndTime()), 1e-6);
    // The first marker got the edit itself: its goal holds.
    const Motion original = Curved(Eigen::Vector3d::Zero());
    if (op == EditOp::kTemporalTranslate) {
      EXPECT_NEAR(markers[0].pieces[0].graph().Distance(4.0), original.graph().Distance(4.0) + 60.0, 1e-9);
    }
    if (op == EditOp::kTimeScale) EXPECT_NEAR(markers[1].pieces[0].EndTime(), original.EndTime() + 0.4 * 3.0, 1e-6);
  }
}

TEST(ApplyEdit, ASpatialMoveMovesEveryNamedMarkerAlike) {
  std::vector<MarkerMotions> markers = {{"A", {Curved(Eigen::Vector3d::Zero())}}, {"B", {Curved(Eigen::Vector3d(0, 240, 0))}}};
  const Eigen::Vector3d a0 = markers[0].pieces[0].Position(4.5), b0 = markers[1].pieces[0].Position(4.5);
  Edit e;
  e.op = EditOp::kSpatialTranslate;
  e.time_s = 4.5;
  e.range = {3.0, 6.0};
  e.vector_mm = Eigen::Vector3d(0, 0, 25);
  std::vector<std::string> warnings;
  ASSERT_TRUE(ApplyEdit(e, 120.0, &markers, &warnings).ok());
  EXPECT_LT((markers[0].pieces[0].Position(4.5) - (a0 + e.vector_mm)).norm(), 1e-6);
  EXPECT_LT((markers[1].pieces[0].Position(4.5) - (b0 + e.vector_mm)).norm(), 1e-6);
}

TEST(ApplyEdit, LaterPiecesFollowAChangeOfDurationAndMissingPiecesAreNamed) {
  // C: two pieces, the second after the edited range.
  std::vector<MarkerMotions> markers = {{"A", {Curved(Eigen::Vector3d::Zero())}},
                                        {"C", {Curved(Eigen::Vector3d(0, 500, 0), 0.0, 4.0), Curved(Eigen::Vector3d(0, 500, 0), 7.0, 10.0)}}};
  Edit e;
  e.op = EditOp::kTimeScale;
  e.range = {1.0, 3.0};
  e.factor = 1.5;
  std::vector<std::string> warnings;
  ASSERT_TRUE(ApplyEdit(e, 120.0, &markers, &warnings).ok());
  EXPECT_NEAR(markers[1].pieces[1].StartTime(), 8.0, 1e-9);
  EXPECT_NEAR(markers[1].pieces[1].EndTime(), 11.0, 1e-9);
  // A range only A covers: with every marker, C is left with a warning; named, it fails.
  Edit late = e;
  late.range = {5.0, 6.0};
  ASSERT_TRUE(ApplyEdit(late, 120.0, &markers, &warnings).ok());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("'C'"), std::string::npos);
  late.markers = {"C"};
  const Status s = ApplyEdit(late, 120.0, &markers, &warnings);
  EXPECT_NE(s.message().find("range_s [5, 6] s holds a gap of marker 'C'"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("pieces [0, 5], [8, 11] s"), std::string::npos) << s.message();
  // Outside the marker's motion, or past one of its ends: said so, with the motion's span.
  late.range = {20.0, 21.0};
  EXPECT_NE(ApplyEdit(late, 120.0, &markers, &warnings).message().find("range_s [20, 21] s lies outside marker 'C': its motion runs from 0 s to 11 s"),
            std::string::npos);
  late.range = {10.0, 12.0};
  EXPECT_NE(ApplyEdit(late, 120.0, &markers, &warnings).message().find("runs past the ends of marker 'C'"), std::string::npos);
  late.markers = {"Z"};
  EXPECT_NE(ApplyEdit(late, 120.0, &markers, &warnings).message().find("no marker named 'Z'"), std::string::npos);
}

// --- The warp itself -------------------------------------------------------------------

// Forward is the warp's inverse, inside the range too, and a motion that holds only a part
// of the range (it starts or ends inside it, as a marker's piece beside a gap does) starts
// and ends at the warped times of its own ends, and is where it was at w(t) at the frames.
TEST(TimeWarp, APieceOverAPartOfTheRangeStartsAndEndsAtItsWarpedTimes) {
  const Motion reference = Curved(Eigen::Vector3d::Zero());
  const TimeRange range{3.0, 6.0};
  const Motion scaled = TimeScale(reference, range, 1.4).value();
  const TimeWarp warp = TimeWarp::FromEdit(reference.graph(), scaled.graph(), {3.0, 3.0 + 1.4 * 3.0}).value();
  EXPECT_NEAR(warp.shift_s(), 1.2, 1e-12);
  for (int i = 0; i <= 100; ++i) {
    const double t = 2.0 + 5.0 * i / 100.0;  // before, inside and after the old range
    EXPECT_NEAR(warp(warp.Forward(t)), t, 1e-9) << t;
  }
  const Eigen::Vector3d o(0, 300, 0);
  for (const Motion& piece : {Curved(o, 4.0, 10.0), Curved(o, 0.0, 5.0), Curved(o, 3.5, 5.5)}) {
    SCOPED_TRACE(std::to_string(piece.StartTime()) + " to " + std::to_string(piece.EndTime()));
    const Motion w = WarpMotion(piece, warp, 120.0).value();
    EXPECT_NEAR(w.StartTime(), warp.Forward(piece.StartTime()), 1e-12);
    EXPECT_NEAR(w.EndTime(), warp.Forward(piece.EndTime()), 1e-12);
    EXPECT_NEAR(warp(w.StartTime()), piece.StartTime(), 1e-9);  // it starts showing its own start
    EXPECT_NEAR(warp(w.EndTime()), piece.EndTime(), 1e-9);
    EXPECT_EQ(&w.path(), &piece.path());
    const FrameTimes frames = FrameTimesWithin(w.StartTime(), w.EndTime(), 120.0);
    double worst = 0.0;
    for (int64_t i = 0; i < frames.count; ++i) {
      const double t = frames.Time(i);
      worst = std::max(worst, (w.Position(t) - piece.Position(warp(t))).norm());
    }
    EXPECT_LT(worst, 1e-6);
    EXPECT_GT(frames.count, 100);
  }
  // Wholly before the range: kept; wholly after it: later by the shift, exactly.
  const Motion early = Curved(o, 0.0, 2.5), late = Curved(o, 6.5, 10.0);
  EXPECT_EQ(WarpMotion(early, warp, 120.0).value().graph().curve().knots(), early.graph().curve().knots());
  const Motion moved = WarpMotion(late, warp, 120.0).value();
  EXPECT_NEAR(moved.StartTime(), 7.7, 1e-12);
  EXPECT_NEAR(moved.graph().Distance(9.0), late.graph().Distance(9.0 - 1.2), 1e-9);
}

}  // namespace
}  // namespace mocap
