// Direct manipulation (the camera itself: camera_test.cpp): the closest point to the mouse
// ray finds the point under the mouse, drags give the deltas the tools take, range bars sit
// where the mouse is with an orthonormal Frenet frame, and drag sessions never drift.
#include "mocap/edit/manipulation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "mocap/edit/graph_edit.h"

namespace mocap {
namespace {

// A gently curving path in front of the default camera, and an uneven speed.
Motion Walk() {
  std::vector<Bezier3> segments;
  for (int i = 0; i < 4; ++i) {
    const double x0 = -1200 + 600.0 * i, x1 = x0 + 600.0;
    segments.push_back(
        Bezier3{{Eigen::Vector3d(x0, 100.0 * std::sin(i), 900 + 50.0 * (i % 2)),
                 Eigen::Vector3d(x0 + 200, 150.0 * std::sin(i), 950),
                 Eigen::Vector3d(x1 - 200, 150.0 * std::sin(i + 1), 950),
                 Eigen::Vector3d(x1, 100.0 * std::sin(i + 1), 900 + 50.0 * ((i + 1) % 2))}});
  }
  MotionPath path{PiecewiseBezier3(segments)};
  const double l = path.Length();
  const PiecewiseBezier1 s({0.0, 4.0}, {Bezier1{{0.0, 0.2 * l, 0.6 * l, l}}});
  return Motion::Create(std::move(path), MotionGraph::FromCurve(s).value()).value();
}

TEST(Manipulation, TheClosestPointToTheMouseRayIsThePointUnderTheMouse) {
  const Motion m = Walk();
  const Camera camera;
  for (double t : {0.5, 1.7, 3.2}) {
    const Eigen::Vector2d mouse = camera.Project(m.Position(t));
    const CurveParameter u = ClosestPathParameterToRay(m.path(), camera.RayThrough(mouse));
    EXPECT_LT((m.path().Position(u) - m.Position(t)).norm(), 1e-5) << t;
    // Dragging to where the object will be 60 mm on gives delta_s = 60.
    const double target_s = m.graph().Distance(t) + 60.0;
    EXPECT_NEAR(TemporalDragDelta(m, t, camera, camera.Project(m.path().PointAtDistance(target_s))),
                60.0, 1e-5);
  }
}

TEST(Manipulation, FilmPlaneDragMovesParallelToTheFilm) {
  const Camera camera;
  const Eigen::Vector3d q(200, 100, 950);
  const Eigen::Vector3d move = 35.0 * camera.Right() - 20.0 * camera.Down();
  const Eigen::Vector3d delta = FilmPlaneDrag(camera, q, camera.Project(q + move));
  EXPECT_LT((delta - move).norm(), 1e-9);
  EXPECT_NEAR(delta.dot(camera.Forward()), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(VelocityDragDelta(2.5, 1.0 / 120.0), 300.0);
}

TEST(Manipulation, RangeBarsSitUnderTheMouseWithAFrenetFrame) {
  const Motion m = Walk();
  const Camera camera;
  for (double t : {0.8, 2.9}) {
    const RangeBar bar = PlaceRangeBar(m, camera, camera.Project(m.Position(t)));
    EXPECT_NEAR(bar.time_s, t, 1e-6);
    EXPECT_LT((bar.position - m.Position(t)).norm(), 1e-5);
    EXPECT_NEAR(bar.tangent.norm(), 1.0, 1e-12);
    EXPECT_NEAR(bar.normal.norm(), 1.0, 1e-12);
    EXPECT_NEAR(bar.tangent.dot(bar.normal), 0.0, 1e-12);
    EXPECT_LT((bar.tangent.cross(bar.normal) - bar.binormal).norm(), 1e-12);
  }
}

TEST(DragSession, EveryUpdateStartsFromTheStartState) {
  const Motion m = Walk();
  DragSession drag(m, [](const Motion& start, double v) {
    return TemporalTranslate(start, 2.0, v, {1.0, 3.0});
  });
  const Motion first = drag.Update(10.0).value();
  for (double v : {12.0, 30.0, -5.0, 20.0}) ASSERT_TRUE(drag.Update(v).ok());
  const Motion again = drag.Update(10.0).value();
  for (double t = 0.0; t <= 4.0; t += 0.01)
    ASSERT_EQ(again.graph().Distance(t), first.graph().Distance(t)) << t;  // bit for bit
  EXPECT_FALSE(drag.Update(1e6).ok());  // refused, and the last good state kept
  EXPECT_EQ(drag.Current().graph().Distance(2.0), first.graph().Distance(2.0));
  EXPECT_EQ(drag.Cancel().graph().Distance(2.0), m.graph().Distance(2.0));
  EXPECT_EQ(drag.Commit().graph().Distance(2.0), first.graph().Distance(2.0));
}

}  // namespace
}  // namespace mocap
