// Edits on several markers: timing edits keep a rigid body rigid at every frame (one warp
// of the take's clock for every named marker, gaps and all), a spatial move moves every
// named marker alike, later pieces follow a change of duration, and markers that cannot
// take a spatial edit are named.
#include "mocap/edit/edit_list.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <optional>
#include <random>
#include <string>

#include "mocap/edit/time_warp.h"
#include "mocap/fit/fit.h"
#include "mocap/motion/resample.h"
#include "portable_random.h"

namespace mocap {
namespace {

// A curved path and a speed that varies: S a monotone cubic over [0, 10] s.
Motion Curved(const Eigen::Vector3d& offset, double t0 = 0.0, double t1 = 10.0) {
  std::vector<Bezier3> segments;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d a(200.0 * i, 80.0 * std::sin(i), 900.0),
        b(200.0 * (i + 1), 80.0 * std::sin(i + 1), 900.0);
    const Eigen::Vector3d ta(200.0, 80.0 * std::cos(i), 20.0),
        tb(200.0, 80.0 * std::cos(i + 1), 20.0);
    segments.push_back(Bezier3{{a + offset, a + offset + ta / 3, b + offset - tb / 3, b + offset}});
  }
  MotionPath path{PiecewiseBezier3(segments)};
  const double l = path.Length();
  const PiecewiseBezier1 s({t0, t1}, {Bezier1{{0.05 * l, 0.2 * l, 0.5 * l, 0.9 * l}}});
  return Motion::Create(std::move(path), MotionGraph::FromCurve(s.Refined({2.5, 5.0, 7.5})).value())
      .value();
}

double RigidError(const std::vector<MarkerMotions>& m, double distance, double start, double end) {
  const FrameTimes frames = FrameTimesWithin(start, end, 120.0);
  const Eigen::MatrixX3d a = Resample(m[0].pieces[0], frames), b = Resample(m[1].pieces[0], frames);
  double worst = 0;
  for (int64_t i = 0; i < frames.count; ++i)
    worst = std::max(worst, std::abs((a.row(i) - b.row(i)).norm() - distance));
  return worst;
}

TEST(EditOps, NamesGoBothWays) {
  int count = 0;
  for (EditOp op : {EditOp::kTemporalTranslate, EditOp::kSpatialTranslate, EditOp::kReach,
                    EditOp::kTimeScale, EditOp::kArcLengthScale, EditOp::kTimeArcLengthScale,
                    EditOp::kVelocity, EditOp::kRemoveSamples, EditOp::kRotate}) {
    EXPECT_EQ(EditOpFromName(EditOpName(op)), op) << EditOpName(op);
    ++count;
  }
  EXPECT_FALSE(EditOpFromName("spin").has_value());
  EXPECT_FALSE(EditOpFromName("").has_value());
  EXPECT_EQ(EditOpNames(),
            "temporal_translate, spatial_translate, reach, time_scale, arc_length_scale, "
            "time_arc_length_scale, velocity, remove_samples, rotate");
  EXPECT_EQ(count, 9);
}

TEST(ApplyEdit, TimingEditsKeepARigidPairRigidAtEveryFrame) {
  const Eigen::Vector3d offset(0, 240, 0);  // two markers of one rigid body
  for (EditOp op : {EditOp::kTemporalTranslate, EditOp::kVelocity, EditOp::kTimeScale}) {
    SCOPED_TRACE(EditOpName(op));
    std::vector<MarkerMotions> markers = {{"A", {Curved(Eigen::Vector3d::Zero())}},
                                          {"B", {Curved(offset)}}};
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
      EXPECT_NEAR(markers[0].pieces[0].graph().Distance(4.0), original.graph().Distance(4.0) + 60.0,
                  1e-9);
    }
    if (op == EditOp::kTimeScale)
      EXPECT_NEAR(markers[1].pieces[0].EndTime(), original.EndTime() + 0.4 * 3.0, 1e-6);
  }
}

TEST(ApplyEdit, ASpatialMoveMovesEveryNamedMarkerAlike) {
  std::vector<MarkerMotions> markers = {{"A", {Curved(Eigen::Vector3d::Zero())}},
                                        {"B", {Curved(Eigen::Vector3d(0, 240, 0))}}};
  const Eigen::Vector3d a0 = markers[0].pieces[0].Position(4.5),
                        b0 = markers[1].pieces[0].Position(4.5);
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

TEST(ApplyEdit, LaterPiecesFollowAChangeOfDuration) {
  // C: two pieces, the second after the edited range.
  std::vector<MarkerMotions> markers = {{"A", {Curved(Eigen::Vector3d::Zero())}},
                                        {"C",
                                         {Curved(Eigen::Vector3d(0, 500, 0), 0.0, 4.0),
                                          Curved(Eigen::Vector3d(0, 500, 0), 7.0, 10.0)}}};
  Edit e;
  e.op = EditOp::kTimeScale;
  e.range = {1.0, 3.0};
  e.factor = 1.5;
  std::vector<std::string> warnings;
  double change = 0.0;
  ASSERT_TRUE(ApplyEdit(e, 120.0, &markers, &warnings, &change).ok());
  EXPECT_NEAR(change, 1.0, 1e-9);
  EXPECT_NEAR(markers[1].pieces[1].StartTime(), 8.0, 1e-9);
  EXPECT_NEAR(markers[1].pieces[1].EndTime(), 11.0, 1e-9);
  EXPECT_TRUE(warnings.empty());
}

// Spatial edits keep editing each marker's piece over the range: with every marker, one
// that has none there is left with a warning; named, it fails, saying why.
TEST(ApplyEdit, SpatialEditsNameTheMarkersThatHaveNoPieceOverTheRange) {
  std::vector<MarkerMotions> markers = {{"A", {Curved(Eigen::Vector3d::Zero(), 0.0, 11.0)}},
                                        {"C",
                                         {Curved(Eigen::Vector3d(0, 500, 0), 0.0, 5.0),
                                          Curved(Eigen::Vector3d(0, 500, 0), 8.0, 11.0)}}};
  const std::vector<MarkerMotions> before = markers;
  for (EditOp op : {EditOp::kArcLengthScale, EditOp::kSpatialTranslate}) {
    SCOPED_TRACE(EditOpName(op));
    markers = before;
    Edit e;
    e.op = op;
    e.range = {5.5, 6.5};
    e.time_s = 6.0;
    e.factor = 1.2;
    e.vector_mm = Eigen::Vector3d(0, 0, 20);
    std::vector<std::string> warnings;
    ASSERT_TRUE(ApplyEdit(e, 120.0, &markers, &warnings).ok());
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("marker 'C' has no fitted motion over range_s; left unedited"),
              std::string::npos)
        << warnings[0];
    // C as it was, bit for bit; A edited.
    for (size_t p = 0; p < 2; ++p)
      EXPECT_EQ(markers[1].pieces[p].graph().curve().knots(),
                before[1].pieces[p].graph().curve().knots());
    EXPECT_EQ(&markers[1].pieces[0].path(), &before[1].pieces[0].path());
    EXPECT_GT((markers[0].pieces[0].Position(6.0) - before[0].pieces[0].Position(6.0)).norm(), 1.0);
    e.markers = {"C"};
    const Status s = ApplyEdit(e, 120.0, &markers, &warnings);
    EXPECT_NE(s.message().find("range_s [5.5, 6.5] s holds a gap of marker 'C'"), std::string::npos)
        << s.message();
    EXPECT_NE(s.message().find("pieces [0, 5], [8, 11] s"), std::string::npos) << s.message();
    // Outside the marker's motion, or past one of its ends: said so, with the motion's span.
    e.range = {20.0, 21.0};
    e.time_s = 20.5;
    EXPECT_NE(
        ApplyEdit(e, 120.0, &markers, &warnings)
            .message()
            .find("range_s [20, 21] s lies outside marker 'C': its motion runs from 0 s to 11 s"),
        std::string::npos);
    e.range = {10.0, 12.0};
    e.time_s = 11.0;
    EXPECT_NE(
        ApplyEdit(e, 120.0, &markers, &warnings).message().find("runs past the ends of marker 'C'"),
        std::string::npos);
    e.markers = {"Z"};
    EXPECT_NE(ApplyEdit(e, 120.0, &markers, &warnings).message().find("no marker named 'Z'"),
              std::string::npos);
  }
}

// --- The warp itself -------------------------------------------------------------------

// Forward is the warp's inverse, inside the range too, and a motion that holds only a part
// of the range (it starts or ends inside it, as a marker's piece beside a gap does) starts
// and ends at the warped times of its own ends, and is where it was at w(t) at the frames.
TEST(TimeWarp, APieceOverAPartOfTheRangeStartsAndEndsAtItsWarpedTimes) {
  const Motion reference = Curved(Eigen::Vector3d::Zero());
  const TimeRange range{3.0, 6.0};
  const Motion scaled = TimeScale(reference, range, 1.4).value();
  const TimeWarp warp =
      TimeWarp::FromEdit(reference.graph(), scaled.graph(), {3.0, 3.0 + 1.4 * 3.0}).value();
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
  EXPECT_EQ(WarpMotion(early, warp, 120.0).value().graph().curve().knots(),
            early.graph().curve().knots());
  const Motion moved = WarpMotion(late, warp, 120.0).value();
  EXPECT_NEAR(moved.StartTime(), 7.7, 1e-12);
  EXPECT_NEAR(moved.graph().Distance(9.0), late.graph().Distance(9.0 - 1.2), 1e-9);
}

// --- One clock for a set of markers -----------------------------------------------------

// A rigid body of four markers (a triangle and one point off its plane) that turns about
// two axes and travels, sampled exactly at 120 Hz; one marker has `gap` missing (longer
// than the bridged gaps, so it is fitted in two pieces). Seeded: the body's shape and its
// motion vary.
std::vector<MarkerMotions> RigidSet(uint64_t seed, size_t gapped, TimeRange gap,
                                    double seconds = 8.0) {
  std::mt19937_64 rng(seed);
  ::mocap::testing::PortableUniform unit(-1.0, 1.0);
  const std::vector<Eigen::Vector3d> body = {
      Eigen::Vector3d(0, 0, 0) + 20 * Eigen::Vector3d(unit(rng), unit(rng), 0),
      Eigen::Vector3d(220, 0, 0) + 20 * Eigen::Vector3d(unit(rng), unit(rng), 0),
      Eigen::Vector3d(80, 170, 0) + 20 * Eigen::Vector3d(unit(rng), unit(rng), 0),
      Eigen::Vector3d(90, 60, 140) + 20 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng))};
  const double spin = 0.5 + 0.2 * unit(rng), tilt = 0.25 + 0.1 * unit(rng),
               speed = 450 + 100 * unit(rng), phase = 3 * unit(rng);
  auto at = [&](size_t k, double t) -> Eigen::Vector3d {
    const Eigen::Matrix3d r =
        (Eigen::AngleAxisd(spin * t + 0.15 * std::sin(1.1 * t + phase), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(tilt * std::sin(0.7 * t), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const Eigen::Vector3d c(speed * t + 40 * std::sin(t + phase), 200 * std::sin(0.4 * t),
                            900 + 40 * std::sin(0.9 * t));
    return c + r * body[k];
  };
  const double rate = 120.0;
  const auto n = static_cast<Eigen::Index>(std::llround(seconds * rate));
  FitOptions options;
  options.tolerance_mm = 0.1;  // exact samples: no noise to estimate the tolerance from
  std::vector<MarkerMotions> markers;
  for (size_t k = 0; k < body.size(); ++k) {
    Track track;
    track.name = std::string("M") + std::to_string(k);
    track.positions_mm.resize(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / rate;
      const bool missing = k == gapped && t > gap.start_s && t < gap.end_s;
      track.positions_mm.row(i) = missing ? Eigen::RowVector3d::Constant(std::nan(""))
                                          : Eigen::RowVector3d(at(k, t).transpose());
    }
    const TrackFit fit = FitTrack(track, rate, 0, options).value();
    MarkerMotions m{track.name, {}};
    for (const FitPiece& p : fit.pieces) m.pieces.push_back(p.motion);
    markers.push_back(std::move(m));
  }
  EXPECT_EQ(markers[gapped].pieces.size(), 2u) << "the gap must split the marker";
  return markers;
}

// The piece of a marker whose time span holds t (to the resampling's 1e-9 s), or nullptr.
const Motion* PieceAt(const MarkerMotions& m, double t) {
  for (const Motion& p : m.pieces) {
    if (t >= p.StartTime() - 1e-9 && t <= p.EndTime() + 1e-9) return &p;
  }
  return nullptr;
}

// The old time of new time t, read off the reference (its piece before and after the
// edit): the time at which it had come as far as it now has at t.
double OldTime(const Motion& before, const Motion& after, TimeRange range, double t) {
  const double shift = after.EndTime() - before.EndTime();
  if (t <= range.start_s) return t;
  if (t >= range.end_s + shift) return t - shift;
  const double s = after.graph().Distance(t);
  double lo = range.start_s, hi = range.end_s;
  for (int i = 0; i < 200 && hi > lo; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (before.graph().Distance(mid) < s ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// One clock: at every frame t of the edited take, every marker is where the unedited fit
// had it at one old time w(t) (the reference's), or in a gap where the fit had one at
// w(t); so every distance between two markers is the unedited one at w(t). Frames whose
// w(t) falls within 1e-7 s of a piece's end inside the range are not judged (the two
// bisections may round to either side).
void ExpectOneClock(const std::vector<MarkerMotions>& before,
                    const std::vector<MarkerMotions>& after, size_t ref, size_t ref_piece,
                    TimeRange range, double rate) {
  double end = 0.0;
  for (const MarkerMotions& m : after) {
    for (const Motion& p : m.pieces) end = std::max(end, p.EndTime());
  }
  const Motion& ref_before = before[ref].pieces[ref_piece];
  const Motion& ref_after = after[ref].pieces[ref_piece];
  double worst_position = 0.0, worst_distance = 0.0;
  int mismatched_gaps = 0, judged = 0, skipped = 0;
  std::string first_mismatch;
  for (int64_t i = 0; static_cast<double>(i) / rate <= end + 1e-9; ++i) {
    const double t = static_cast<double>(i) / rate;
    const double w = OldTime(ref_before, ref_after, range, t);
    std::vector<std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>>> at(
        before.size());  // (old, new)
    for (size_t k = 0; k < before.size(); ++k) {
      bool near_end = false;
      for (const Motion& p : before[k].pieces) {
        for (double b : {p.StartTime(), p.EndTime()})
          near_end |= b > range.start_s && b < range.end_s && std::abs(w - b) < 1e-7;
      }
      if (near_end) {
        ++skipped;
        continue;
      }
      const Motion* old_piece = PieceAt(before[k], w);
      const Motion* new_piece = PieceAt(after[k], t);
      ++judged;
      if ((old_piece == nullptr) != (new_piece == nullptr)) {
        if (mismatched_gaps++ == 0) {
          first_mismatch = before[k].name + " at t = " + std::to_string(t) +
                           " (w = " + std::to_string(w) +
                           "): " + (old_piece ? "a gap now" : "not a gap now");
        }
        continue;
      }
      if (old_piece == nullptr) continue;
      at[k] = std::make_pair(old_piece->Position(w), new_piece->Position(t));
      worst_position = std::max(worst_position, (at[k]->first - at[k]->second).norm());
    }
    for (size_t j = 0; j < at.size(); ++j) {
      for (size_t k = j + 1; k < at.size(); ++k) {
        if (!at[j] || !at[k]) continue;
        const double was = (at[j]->first - at[k]->first).norm(),
                     is = (at[j]->second - at[k]->second).norm();
        worst_distance = std::max(worst_distance, std::abs(is - was));
      }
    }
  }
  EXPECT_EQ(mismatched_gaps, 0) << first_mismatch;
  EXPECT_LT(worst_position, 1e-6) << "mm: a marker away from where the fit had it at w(t)";
  EXPECT_LT(worst_distance, 1e-6) << "mm: a distance between two markers changed";
  EXPECT_GT(judged, 1000);
  EXPECT_LT(skipped, 10);
}

TEST(ApplyEdit, TimeScaleOnAllIsOneClockForARigidSetWithAGap) {
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937_64 rng(seed * 7919);
    ::mocap::testing::PortableUniform u(0.0, 1.0);
    // The gap (0.8 s, over the bridged 0.5 s) inside the range; the gapped marker is
    // sometimes the first, so the reference is then the next one.
    const size_t gapped = seed % 3;
    const double gap_start = 2.5 + u(rng);
    const TimeRange gap{gap_start, gap_start + 0.8};
    const TimeRange range{gap.start_s - 0.3 - u(rng), gap.end_s + 0.3 + u(rng)};
    const double factor = 0.6 + 1.2 * u(rng);
    const std::vector<MarkerMotions> before = RigidSet(seed, gapped, gap);
    std::vector<MarkerMotions> markers = before;
    Edit e;
    e.op = EditOp::kTimeScale;  // markers empty: "all"
    e.range = range;
    e.factor = factor;
    std::vector<std::string> warnings;
    double change = 0.0;
    const Status s = ApplyEdit(e, 120.0, &markers, &warnings, &change);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    const size_t ref = gapped == 0 ? 1 : 0;
    ExpectOneClock(before, markers, ref, 0, range, 120.0);
    // The duration changes by (factor - 1) width, for every marker alike.
    const double shift = (factor - 1.0) * range.Width();
    EXPECT_NEAR(change, shift, 1e-9);
    for (const MarkerMotions& m : markers)
      EXPECT_NEAR(m.pieces.back().EndTime(), before[0].pieces.back().EndTime() + shift, 1e-9)
          << m.name;
    // The gapped marker's gap is at the warped times of its ends.
    const MarkerMotions& g = markers[gapped];
    ASSERT_EQ(g.pieces.size(), 2u);
    const Motion &ref_before = before[ref].pieces[0], &ref_after = markers[ref].pieces[0];
    EXPECT_NEAR(OldTime(ref_before, ref_after, range, g.pieces[0].EndTime()),
                before[gapped].pieces[0].EndTime(), 1e-9);
    EXPECT_NEAR(OldTime(ref_before, ref_after, range, g.pieces[1].StartTime()),
                before[gapped].pieces[1].StartTime(), 1e-9);
    EXPECT_NEAR(g.pieces[0].StartTime(), 0.0, 1e-12);
  }
}

// Temporal translation, velocity and a reach to a point on the path are timing edits too:
// on every marker with one marker gapped in the range, the same one clock.
TEST(ApplyEdit, TemporalTranslateVelocityAndReachOnAllAreOneClock) {
  for (uint64_t seed = 11; seed <= 13; ++seed) {
    std::mt19937_64 rng(seed);
    ::mocap::testing::PortableUniform u(0.0, 1.0);
    const size_t gapped = seed % 2;  // sometimes the first marker
    const double gap_start = 3.0 + u(rng);
    const TimeRange gap{gap_start, gap_start + 0.7};
    const TimeRange range{gap.start_s - 0.5 - u(rng), gap.end_s + 0.5 + u(rng)};
    const std::vector<MarkerMotions> before = RigidSet(seed, gapped, gap);
    const size_t ref = gapped == 0 ? 1 : 0;
    for (EditOp op : {EditOp::kTemporalTranslate, EditOp::kVelocity, EditOp::kReach}) {
      SCOPED_TRACE(std::string(EditOpName(op)) + " seed " + std::to_string(seed));
      std::vector<MarkerMotions> markers = before;
      Edit e;
      e.op = op;
      e.range = range;
      e.time_s = range.start_s + (0.3 + 0.4 * u(rng)) * range.Width();
      e.delta_mm = 60.0 * (u(rng) - 0.5);
      e.delta_mm_per_s = 120.0 * (u(rng) - 0.5);
      const Motion& r = before[ref].pieces[0];
      e.vector_mm =
          r.path().PointAtDistance(r.graph().Distance(e.time_s) + 25.0);  // on the reference's path
      std::vector<std::string> warnings;
      double change = 1.0;
      const Status s = ApplyEdit(e, 120.0, &markers, &warnings, &change);
      ASSERT_TRUE(s.ok()) << s.message();
      EXPECT_TRUE(warnings.empty()) << warnings.front();
      EXPECT_NEAR(change, 0.0, 1e-9);  // these keep the duration
      ExpectOneClock(before, markers, ref, 0, range, 120.0);
      // The reference got the edit itself: at time_s it is where the edit put it.
      if (op == EditOp::kTemporalTranslate) {
        EXPECT_NEAR(markers[ref].pieces[0].graph().Distance(e.time_s),
                    r.graph().Distance(e.time_s) + e.delta_mm, 1e-9);
      }
      if (op == EditOp::kReach)
        EXPECT_LT((markers[ref].pieces[0].Position(e.time_s) - e.vector_mm).norm(), 1e-6);
      if (op == EditOp::kVelocity) {
        EXPECT_NEAR(markers[ref].pieces[0].graph().Velocity(e.time_s),
                    r.graph().Velocity(e.time_s) + e.delta_mm_per_s, 1e-6);
      }
      ASSERT_EQ(markers[gapped].pieces.size(), 2u);
      EXPECT_NEAR(OldTime(r, markers[ref].pieces[0], range, markers[gapped].pieces[0].EndTime()),
                  before[gapped].pieces[0].EndTime(), 1e-9);
    }
  }
}

// With no marker over the whole range, a time scale's warp is the clock's own: the range
// lasts `factor` times as long, and in its middle (away from the end corrections, which
// act over a quarter of it at each end) new time t shows old time start + (t - start) /
// factor exactly. Derived by hand: [2, 4] s by 2 is [2, 6] s; its middle [3, 5] s shows
// [2.5, 3.5] s, so a gap (2.9, 3.1) s moves to (3.8, 4.2) s; later motion is 2 s later.
TEST(ApplyEdit, ATimeScaleOverGapsOfEveryMarkerWarpsTheClockItself) {
  const Eigen::Vector3d o(0, 300, 0);
  const std::vector<MarkerMotions> before = {
      {"A",
       {Curved(Eigen::Vector3d::Zero(), 0.0, 2.9), Curved(Eigen::Vector3d::Zero(), 3.1, 10.0)}},
      {"B", {Curved(o, 0.0, 1.5), Curved(o, 4.5, 10.0)}}};
  std::vector<MarkerMotions> markers = before;
  Edit e;
  e.op = EditOp::kTimeScale;
  e.range = {2.0, 4.0};
  e.factor = 2.0;
  std::vector<std::string> warnings;
  double change = 0.0;
  const Status s = ApplyEdit(e, 120.0, &markers, &warnings, &change);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(warnings.empty());
  EXPECT_NEAR(change, 2.0, 1e-12);
  const MarkerMotions &a = markers[0], &b = markers[1];
  ASSERT_EQ(a.pieces.size(), 2u);
  ASSERT_EQ(b.pieces.size(), 2u);
  EXPECT_NEAR(a.pieces[0].EndTime(), 3.8, 1e-9);
  EXPECT_NEAR(a.pieces[1].StartTime(), 4.2, 1e-9);
  EXPECT_NEAR(a.pieces[1].EndTime(), 12.0, 1e-9);
  // At the frames: the middle by hand, before the range as it was, after it 2 s later.
  for (int i = 0; i <= 12 * 120; ++i) {
    const double t = i / 120.0;
    double w = t;
    if (t >= 3.0 && t <= 5.0)
      w = 2.0 + (t - 2.0) / 2.0;
    else if (t >= 6.0)
      w = t - 2.0;
    else if (t > 2.0)
      continue;  // the end corrections: judged by the one-clock test
    for (size_t k = 0; k < 2; ++k) {
      const Motion* was = PieceAt(before[k], w);
      const Motion* is = PieceAt(markers[k], t);
      ASSERT_EQ(was == nullptr, is == nullptr) << before[k].name << " t = " << t;
      if (was != nullptr)
        EXPECT_LT((was->Position(w) - is->Position(t)).norm(), 1e-6)
            << before[k].name << " t = " << t;
    }
  }
  // B's first piece ends before the range: the same motion; its second starts after the
  // range: S moved by exactly 2 s, on the same path.
  EXPECT_EQ(b.pieces[0].graph().curve().knots(), before[1].pieces[0].graph().curve().knots());
  EXPECT_NEAR(b.pieces[1].StartTime(), 6.5, 1e-12);
  EXPECT_EQ(&b.pieces[1].path(), &before[1].pieces[1].path());
  for (int i = 0; i <= 100; ++i) {
    const double t = 4.5 + 5.5 * i / 100.0;
    EXPECT_NEAR(b.pieces[1].graph().Distance(t + 2.0), before[1].pieces[1].graph().Distance(t),
                1e-9);
  }
  // Named alone, B (whose gap holds the range) takes the same clock.
  std::vector<MarkerMotions> alone = before;
  e.markers = {"B"};
  ASSERT_TRUE(ApplyEdit(e, 120.0, &alone, &warnings, &change).ok());
  EXPECT_NEAR(alone[1].pieces[1].StartTime(), 6.5, 1e-12);
  EXPECT_EQ(alone[0].pieces[1].StartTime(), 3.1);  // A, not named, untouched
  // A range past the named markers' motion has no clock to scale.
  e.range = {11.0, 13.0};
  const Status past = ApplyEdit(e, 120.0, &alone, &warnings, &change);
  EXPECT_NE(past.message().find("time_scale over range_s [11, 13] s: the range must lie within the "
                                "named markers' motion, which runs from 0 s to 12 s"),
            std::string::npos)
      << past.message();
  EXPECT_NE(past.message().find("runs past the ends of marker 'B'"), std::string::npos)
      << past.message();
  // A temporal translation or a velocity change needs a marker over the range to follow.
  for (EditOp op : {EditOp::kTemporalTranslate, EditOp::kVelocity}) {
    Edit t = e;
    t.op = op;
    t.markers.clear();
    t.range = {2.0, 4.0};
    t.time_s = 3.0;
    t.delta_mm = 10.0;
    t.delta_mm_per_s = 10.0;
    std::vector<MarkerMotions> copy = before;
    const Status refused = ApplyEdit(t, 120.0, &copy, &warnings, &change);
    EXPECT_NE(
        refused.message().find(
            std::string(EditOpName(op)) +
            " over range_s [2, 4] s: no named marker has a fitted motion over the whole range"),
        std::string::npos)
        << refused.message();
    EXPECT_EQ(copy[0].pieces[0].EndTime(), 2.9);  // nothing changed
  }
}

// Nothing changes unless every piece can be warped: a reference that stands still over the
// range gives no warp for a marker gapped there, and the whole edit fails naming both.
TEST(ApplyEdit, ATimingEditThatCannotWarpAPieceChangesNothing) {
  MarkerMotions still{"S", {Curved(Eigen::Vector3d::Zero())}};
  const Motion& m = still.pieces[0];
  const double s0 = m.graph().Distance(3.0);
  still.pieces[0] =
      Motion::Create(
          m.shared_path(),
          MotionGraph::FromCurve(
              PiecewiseBezier1({0.0, 3.0, 6.0, 10.0},
                               {Bezier1{{0.0, s0 / 3, 2 * s0 / 3, s0}}, Bezier1{{s0, s0, s0, s0}},
                                Bezier1{{s0, s0 + 10, s0 + 20, s0 + 30}}}))
              .value())
          .value();
  const std::vector<MarkerMotions> before = {still,
                                             {"G",
                                              {Curved(Eigen::Vector3d(0, 200, 0), 0.0, 4.0),
                                               Curved(Eigen::Vector3d(0, 200, 0), 5.0, 10.0)}}};
  std::vector<MarkerMotions> markers = before;
  Edit e;
  e.op = EditOp::kTimeScale;
  e.range = {3.5, 5.5};
  e.factor = 1.5;
  std::vector<std::string> warnings;
  const Status s = ApplyEdit(e, 120.0, &markers, &warnings);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("marker 'G', its piece [0, 4] s: marker 'S': "), std::string::npos)
      << s.message();
  EXPECT_NE(s.message().find("stands still in range_s"), std::string::npos) << s.message();
  EXPECT_EQ(markers[0].pieces[0].EndTime(), 10.0);
  EXPECT_EQ(markers[1].pieces[1].StartTime(), 5.0);
}

}  // namespace
}  // namespace mocap
