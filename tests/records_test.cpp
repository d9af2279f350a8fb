// The small public headers that no concept test named: an edit list's clock (clock_map.h)
// and a stretch of it (time_range.h), the motion path Q (motion_path.h), a chart's ticks
// and mapping (chart.h), the picture views' names (view.h), and the file records a take
// keeps (bvh_record.h, c3d_record.h), each on a hand-derived case.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "mocap/check.h"
#include "mocap/curve/bezier.h"
#include "mocap/edit/clock_map.h"
#include "mocap/edit/time_warp.h"
#include "mocap/io/bvh.h"
#include "mocap/motion/motion_path.h"
#include "mocap/motion/time_range.h"
#include "mocap/plot/chart.h"
#include "mocap/plot/view.h"
#include "mocap/take/bvh_record.h"
#include "mocap/take/c3d_record.h"

namespace mocap {
namespace {

TEST(TimeRange, WidthIsEndLessStart) {
  EXPECT_EQ((TimeRange{1.25, 4.0}.Width()), 2.75);
  EXPECT_EQ((TimeRange{}.Width()), 0.0);
}

// Two time scales of the clock: the output shows the input at w1(w2(t)), and Through undoes
// only the warps from `first` on.
TEST(ClockMap, ComposesItsWarpsInTheOrderTheyWereMade) {
  ClockMap clock;
  EXPECT_TRUE(clock.IsIdentity());
  EXPECT_EQ(clock(3.7), 3.7);
  Result<TimeWarp> w1 = TimeWarp::FromTimeScale(TimeRange{1.0, 2.0}, 2.0);
  Result<TimeWarp> w2 = TimeWarp::FromTimeScale(TimeRange{4.0, 5.0}, 0.5);
  ASSERT_TRUE(w1.ok() && w2.ok());
  clock.Append(*w1);
  clock.Append(*w2);
  EXPECT_FALSE(clock.IsIdentity());
  EXPECT_EQ(clock.size(), 2u);
  for (double t : {0.5, 1.5, 2.9, 4.2, 6.0, 9.0}) {
    EXPECT_EQ(clock(t), (*w1)((*w2)(t))) << t;
    EXPECT_EQ(clock.Through(t, 0), clock(t)) << t;
    EXPECT_EQ(clock.Through(t, 1), (*w2)(t)) << t;
    EXPECT_EQ(clock.Through(t, 2), t) << t;
  }
  // Before every range the clock runs as it did; after the doubled second, one second later.
  EXPECT_EQ(clock(0.5), 0.5);
  EXPECT_NEAR((*w1)(8.0), 7.0, 1e-9);
}

// A straight path of thirds: its length is the chord, a point at distance s lies s along it,
// and the tangent is the chord's direction.
TEST(MotionPath, AStraightPathOfThirdsIsItsChord) {
  const Eigen::Vector3d a(1, 2, 3), d(31, -38, 3);  // 50 mm apart
  const PiecewiseBezier3 q(
      std::vector<Bezier3>{Bezier3{{a, a + (d - a) / 3, a + 2 * (d - a) / 3, d}}});
  const MotionPath path(q);
  EXPECT_FALSE(path.empty());
  EXPECT_NEAR(path.Length(), 50.0, 1e-9);
  for (double s : {0.0, 12.5, 25.0, 49.0, 50.0}) {
    EXPECT_LT((path.PointAtDistance(s) - (a + s / 50.0 * (d - a))).norm(), 1e-7) << s;
  }
  EXPECT_LT((path.PointAtDistance(80.0) - d).norm(), 1e-12);  // clamped to [0, L]
  EXPECT_LT((path.UnitTangent(CurveParameter{0, 0.5}) - (d - a) / 50.0).norm(), 1e-12);
  EXPECT_TRUE(MotionPath().empty());
}

TEST(Chart, TicksAreRoundAndMapToTheArea) {
  const std::vector<double> ticks = plot::NiceTicks(0.0, 10.0, 5);
  ASSERT_FALSE(ticks.empty());
  EXPECT_EQ(ticks.front(), 0.0);
  EXPECT_EQ(ticks.back(), 10.0);
  for (size_t i = 1; i < ticks.size(); ++i) EXPECT_NEAR(ticks[i] - ticks[i - 1], 2.0, 1e-12);
  plot::Chart chart;
  chart.area = cv::Rect(10, 20, 200, 100);
  chart.x0 = -1.0, chart.x1 = 1.0, chart.y0 = 0.0, chart.y1 = 50.0;
  EXPECT_EQ(chart.ToPixel(-1.0, 0.0), cv::Point2d(10, 120));  // bottom left
  EXPECT_EQ(chart.ToPixel(1.0, 50.0), cv::Point2d(210, 20));  // top right
  EXPECT_EQ(chart.ToPixel(0.0, 25.0), cv::Point2d(110, 70));
}

TEST(View, EveryViewNameReadsBack) {
  for (const char* name : {"front", "side", "top", "perspective"}) {
    Result<plot::ViewKind> kind = plot::ParseViewKind(name);
    ASSERT_TRUE(kind.ok()) << name;
    EXPECT_STREQ(plot::ViewKindName(*kind), name);
  }
  EXPECT_FALSE(plot::ParseViewKind("isometric").ok());
}

// A BVH's record: joints parents first, the End Site named after its parent, the channel
// columns in file order, the offsets' text as written.
TEST(BvhRecord, HoldsTheHierarchyAsTheFileWroteIt) {
  const std::string text =
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n JOINT Knee\n {\n  OFFSET 0 -4.50 0\n  CHANNELS 1 "
      "Xrotation\n  End Site\n  {\n   OFFSET 0 -4 0\n  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: "
      ".0083333\n1 2 3 0 0 0 90\n";
  Result<TakeRead> r = ParseBvh(text, "r.bvh");
  ASSERT_TRUE(r.ok()) << r.status().message();
  const BvhRecord& rec = *r->take.bvh;
  ASSERT_EQ(rec.joints.size(), 3u);
  EXPECT_EQ(rec.joints[2].name, "Knee_End");
  EXPECT_TRUE(rec.joints[2].end_site);
  EXPECT_EQ(rec.joints[2].parent, 1);
  EXPECT_EQ(rec.joints[1].first_channel, 6);
  EXPECT_EQ(rec.channel_count, 7);
  EXPECT_EQ(rec.joints[1].offset_text, (std::vector<std::string>{"0", "-4.50", "0"}));
  EXPECT_EQ(rec.frame_time_text, ".0083333");
  EXPECT_EQ(rec.motion(0, 6), 90.0);
  EXPECT_EQ(rec.motion_text[0][6], "90");
  // The end site, 4 units below a knee turned 90 degrees about x (y goes to z), lies 4
  // units along -z of it (10 mm a unit): (10, 20 - 45, 30 - 40) mm.
  EXPECT_LT(
      (r->take.tracks[2].positions_mm.row(0).transpose() - Eigen::Vector3d(10, -25, -10)).norm(),
      1e-9);
}

// A C3D parameter's data in its own types: integers, floats and FORTRAN-ordered text.
TEST(C3dRecord, ParametersGiveTheirNumbersAndStringsBack) {
  const C3dParameter ints = C3dParameter::Int16s(1, "USED", {3, -7}, /*scalar=*/false);
  EXPECT_EQ(ints.type, C3dParameter::kInt16);
  EXPECT_EQ(ints.ElementCount(), 2u);
  EXPECT_EQ(ints.Numbers(), (std::vector<double>{3, -7}));
  const C3dParameter floats = C3dParameter::Floats(1, "RATE", {120.5f});
  EXPECT_EQ(floats.Numbers(), (std::vector<double>{120.5}));
  EXPECT_TRUE(floats.dimensions.empty());  // a scalar
  const C3dParameter text = C3dParameter::Text(1, "LABELS", {"LASI", "RKNEE"});
  EXPECT_EQ(text.type, C3dParameter::kChar);
  EXPECT_EQ(text.dimensions, (std::vector<int>{5, 2}));  // the longest label, then the count
  EXPECT_EQ(text.Strings(), (std::vector<std::string>{"LASI", "RKNEE"}));  // right-trimmed
  const C3dRecord record;
  EXPECT_EQ(record.units, "mm");
  EXPECT_TRUE(record.float_storage);
}

// A broken precondition stops the program naming the file, the line, the condition and what
// was expected.
TEST(CheckDeathTest, ABrokenPreconditionStopsTheProgramSayingWhat) {
  const int three = 3;
  EXPECT_DEATH(MOCAP_CHECK(three == 4, "a four"), "records_test.cpp:[0-9]+.*three == 4.*a four");
}

}  // namespace
}  // namespace mocap
