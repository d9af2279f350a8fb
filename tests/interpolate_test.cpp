#include "mocap/fit/interpolate.h"

#include <gtest/gtest.h>

#include <limits>

#include "options_check.h"
#include "test_util.h"

namespace mocap {
namespace {

Eigen::MatrixX3d Helix(int n, double rate_hz) {
  Eigen::MatrixX3d p(n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = i / rate_hz;
    p.row(i) << 300 * std::cos(2 * t), 300 * std::sin(2 * t), 100 * t;
  }
  return p;
}

TEST(InterpolateMotion, PassesThroughEverySample) {
  const Eigen::MatrixX3d p = Helix(240, 120.0);
  const Motion m = InterpolateMotion(p, 0.25, 120.0).value();
  EXPECT_EQ(m.path().curve().SegmentCount(), 239);
  EXPECT_NEAR(m.StartTime(), 0.25, 1e-15);
  Motion::Cursor cursor;
  for (int i = 0; i < 240; ++i) {
    const double t = 0.25 + i / 120.0;
    EXPECT_LT((m.Position(t) - p.row(i).transpose()).norm(), 1e-9) << i;
    EXPECT_LT((m.Position(t, &cursor) - p.row(i).transpose()).norm(), 1e-6) << i;
  }
  // Between samples it follows the smooth helix closely (C1 spline, 2.6 mm steps).
  for (double t = 0.25; t < 0.25 + 239 / 120.0; t += 0.0037) {
    const double tt = t - 0.25;
    const Eigen::Vector3d truth(300 * std::cos(2 * tt), 300 * std::sin(2 * tt), 100 * tt);
    EXPECT_LT((m.Position(t) - truth).norm(), 0.01) << t;
  }
}

TEST(InterpolateMotion, RejectsGapsAndTooFewSamples) {
  Eigen::MatrixX3d p = Helix(10, 100.0);
  EXPECT_FALSE(InterpolateMotion(p.topRows(1), 0.0, 100.0).ok());
  p(4, 1) = NAN;
  EXPECT_FALSE(InterpolateMotion(p, 0.0, 100.0).ok());
}

TEST(InterpolateMotion, StationaryMarkerStaysPut) {
  Eigen::MatrixX3d p(50, 3);
  p.rowwise() = Eigen::RowVector3d(5, 6, 7);
  const Motion m = InterpolateMotion(p, 0.0, 100.0).value();
  EXPECT_EQ(m.path().Length(), 0.0);
  for (double t = 0; t < 0.5; t += 0.013) EXPECT_EQ(m.Position(t), Eigen::Vector3d(5, 6, 7));
}

TEST(InterpolateTake, ResamplesRunsAndKeepsGaps) {
  Take take;
  take.frame_rate_hz = 100.0;
  take.first_frame = 10;  // starts at 0.1 s
  Track a;
  a.name = "A";
  a.positions_mm = Helix(100, 100.0);
  for (int i = 40; i < 50; ++i) a.positions_mm.row(i).setConstant(NAN);  // a gap
  a.positions_mm.row(60).setConstant(NAN);
  a.positions_mm.row(62).setConstant(NAN);  // row 61 is a lone sample
  take.tracks.push_back(a);
  Track b = a;
  b.name = "B";
  take.tracks.push_back(b);

  // Same rate: the valid samples come back, gaps stay gaps.
  InterpolateTakeOptions same;
  same.markers = {"A"};
  const InterpolateTakeResult r = InterpolateTake(take, same).value();
  ASSERT_EQ(r.take.tracks.size(), 1u);
  EXPECT_EQ(r.take.first_frame, 10);
  EXPECT_EQ(r.take.FrameCount(), 100);
  EXPECT_EQ(r.runs[0], 4);  // 0-39, 50-59, 61, 63-99
  for (int i = 0; i < 100; ++i) {
    if (a.IsValid(i)) {
      EXPECT_LT((r.take.tracks[0].positions_mm.row(i) - a.positions_mm.row(i)).norm(), 1e-6) << i;
    } else {
      EXPECT_FALSE(r.take.tracks[0].IsValid(i)) << i;
    }
  }

  // Double rate: twice the frames within the same span, nothing inside the gaps.
  InterpolateTakeOptions twice;
  twice.rate_hz = 200.0;
  const InterpolateTakeResult d = InterpolateTake(take, twice).value();
  EXPECT_EQ(d.take.first_frame, 20);
  EXPECT_EQ(d.take.FrameCount(), 199);
  const Track& da = d.take.tracks[0];
  for (int i = 0; i < 199; ++i) {
    const double t = (20 + i) / 200.0;
    const double row = t * 100.0 - 10.0;  // position in input rows
    const bool inside = (row <= 39 + 1e-9) || (row >= 50 - 1e-9 && row <= 59 + 1e-9) ||
                        std::abs(row - 61) < 1e-9 || row >= 63 - 1e-9;
    EXPECT_EQ(da.IsValid(i), inside) << i << " row " << row;
  }
  InterpolateTakeOptions missing;
  missing.markers = {"NOPE"};
  EXPECT_FALSE(InterpolateTake(take, missing).ok());
}

TEST(InterpolateTakeOptionsTest, ValidateNamesTheFieldOutOfRange) {
  using O = InterpolateTakeOptions;
  testing::ExpectEachRejectedByName<O>({
      {[](O* o) { o->rate_hz = 0.0; }, "output rate"},
      {[](O* o) { o->rate_hz = 1e9; }, "output rate"},
      {[](O* o) { o->arc_length.max_depth = -1; }, "max_depth"},
      {[](O* o) { o->resample.time_tolerance_s = -1.0; }, "time_tolerance_s"},
  });
  EXPECT_TRUE(ResampleOptions{}.Validate().ok());
}

}  // namespace
}  // namespace mocap
