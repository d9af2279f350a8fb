// The bounds of an edit's numbers (edit/edit_bounds.h) and the edit engine behind them: the
// issue 29 reproducers refused with a message naming the field, the value and the bound, and
// a seeded random run of extreme-but-accepted edits through the library (ApplyEdit, and for
// a BVH take the path `mocap edit` takes) that must neither crash nor write a non-finite
// number.
#include "mocap/edit/edit_bounds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bvh_edit.h"
#include "capture_data.h"
#include "edit_job.h"
#include "edit_json.h"
#include "mocap/edit/edit_list.h"
#include "mocap/edit/skeleton_edit.h"
#include "mocap/io/take_file.h"
#include "mocap/skeleton/skeleton.h"

namespace mocap {
namespace {

Edit Scale(EditOp op, double factor, TimeRange range) {
  Edit e;
  e.op = op;
  e.markers = {"RHAND"};
  e.factor = factor;
  e.range = range;
  return e;
}

Edit AtTime(EditOp op, double t, TimeRange range) {
  Edit e;
  e.op = op;
  e.markers = {"RHAND"};
  e.time_s = t;
  e.range = range;
  e.delta_mm = 5.0;
  e.delta_mm_per_s = 5.0;
  e.vector_mm = Eigen::Vector3d(10, 0, 0);
  e.axis = Eigen::Vector3d(1, 0, 0);
  e.angle_deg = 10.0;
  return e;
}

// The message of a refusal, or "" for none.
std::string Refusal(const Edit& e, const std::optional<EditTake>& take = std::nullopt) {
  const Status s = CheckEditBounds(e, take);
  return s.ok() ? "" : s.message();
}

TEST(EditBounds, GrainFollowsTheClockReading) {
  EXPECT_DOUBLE_EQ(EditTimeGrain(1.0), std::ldexp(1.0, -30));
  EXPECT_DOUBLE_EQ(EditTimeGrain(-1e15), 1e15 * std::ldexp(1.0, -30));
  // Never finer than 2^-30 of the shortest frame interval a take may have.
  EXPECT_DOUBLE_EQ(EditTimeGrain(0.0), EditTimeGrain(1e-6));
}

TEST(EditBounds, RefusesTheTinyTimeScaleFactor) {
  const std::string m = Refusal(Scale(EditOp::kTimeScale, 1e-12, {1.5, 1.6}));
  EXPECT_NE(m.find("field 'factor': 1e-12"), std::string::npos) << m;
  EXPECT_NE(m.find("allowed: at least"), std::string::npos) << m;
  // The bound printed is itself allowed.
  const std::string bound = m.substr(m.find("at least ") + 9);
  const double least = std::stod(bound);
  EXPECT_EQ(Refusal(Scale(EditOp::kTimeScale, least, {1.5, 1.6})), "") << least;
  EXPECT_NE(Refusal(Scale(EditOp::kTimeScale, least / 2, {1.5, 1.6})), "");
  EXPECT_EQ(Refusal(Scale(EditOp::kTimeScale, 0.5, {1.5, 1.6})), "");
}

TEST(EditBounds, RefusesATinyDuration) {
  Edit e = Scale(EditOp::kTimeScale, std::nan(""), {1.5, 1.6});
  e.duration_s = 1e-13;
  const std::string m = Refusal(e);
  EXPECT_NE(m.find("field 'duration_s': 1e-13"), std::string::npos) << m;
  EXPECT_NE(m.find(" s"), std::string::npos) << m;
}

TEST(EditBounds, RefusesNarrowRangesForEveryOp) {
  for (EditOp op : {EditOp::kTimeScale, EditOp::kArcLengthScale, EditOp::kTimeArcLengthScale}) {
    const std::string m = Refusal(Scale(op, 2.0, {1.5, 1.5 + 1e-12}));
    EXPECT_NE(m.find("field 'range_s': [1.5, 1.500000000001] s is 1.00009e-12 s wide"),
              std::string::npos)
        << EditOpName(op) << ": " << m;
    EXPECT_NE(m.find("allowed: at least"), std::string::npos) << m;
  }
  for (EditOp op : {EditOp::kTemporalTranslate, EditOp::kVelocity, EditOp::kSpatialTranslate,
                    EditOp::kReach, EditOp::kRotate}) {
    const std::string m = Refusal(AtTime(op, 1.5 + 5e-16, {1.5, 1.5 + 1e-15}));
    EXPECT_NE(m.find("field 'range_s'"), std::string::npos) << EditOpName(op) << ": " << m;
  }
}

TEST(EditBounds, RefusesATimeAtTheRangesEdge) {
  const double t = std::nextafter(1.5, 2.0);
  const std::string m = Refusal(AtTime(EditOp::kTemporalTranslate, t, {1.5, 1.6}));
  EXPECT_NE(m.find("field 'time_s'"), std::string::npos) << m;
  EXPECT_NE(m.find("inside it"), std::string::npos) << m;
  EXPECT_EQ(Refusal(AtTime(EditOp::kTemporalTranslate, 1.55, {1.5, 1.6})), "");
}

TEST(EditBounds, RefusesATinyPlateauAndCorrection) {
  Edit e = AtTime(EditOp::kTemporalTranslate, 1.55, {1.5, 1.6});
  e.options.shape.k = 1e-12;
  EXPECT_NE(Refusal(e).find("field 'shape.k'"), std::string::npos) << Refusal(e);
  e.options.shape.k = 0.0;  // no plateau at all
  EXPECT_EQ(Refusal(e), "");
  Edit s = Scale(EditOp::kArcLengthScale, 2.0, {1.5, 1.6});
  s.options.correction_k = 1e-12;
  EXPECT_NE(Refusal(s).find("field 'correction_k'"), std::string::npos) << Refusal(s);
}

TEST(EditBounds, FarFromZeroTheGrainIsCoarse) {
  // At 1e15 s a double steps by 0.125 s: a 1 s range is a few ulps, refused; 1e9 s is fine.
  EXPECT_NE(Refusal(Scale(EditOp::kTimeScale, 2.0, {1e15, 1e15 + 1.0})), "");
  EXPECT_EQ(Refusal(Scale(EditOp::kTimeScale, 2.0, {1e15, 1e15 + 1e9})), "");
  // At the ends of the doubles: a width that overflows, a factor far below its bound.
  const std::string tiny = Refusal(Scale(EditOp::kTimeScale, 1e-300, {-1e308, 1e308}));
  EXPECT_NE(tiny.find("field 'range_s'"), std::string::npos) << tiny;
  const std::string sub = Refusal(Scale(EditOp::kTimeScale, 1e-300, {0.0, 1e307}));
  EXPECT_NE(sub.find("field 'factor': 1e-300"), std::string::npos) << sub;
  // A factor that overflows the range's end.
  const std::string m = Refusal(Scale(EditOp::kTimeScale, 1e15, {0.0, 1e300}));
  EXPECT_NE(m.find("longer than a double holds"), std::string::npos) << m;
}

TEST(EditBounds, TheTakeBoundsTheNewLength) {
  EditTake take{{0.0, 10.0}, 120.0, 5.0};
  // The motion after the range moved where doubles no longer resolve the frames.
  const std::string far = Refusal(Scale(EditOp::kTimeScale, 1e15, {1.5, 1.6}), take);
  EXPECT_NE(far.find("field 'factor': 1e+15 would move the motion after range_s [1.5, 1.6] s to "
                     "1e+14 s, where the edit engine resolves only"),
            std::string::npos)
      << far;
  EXPECT_NE(far.find("and the frames; allowed: at most 8.947"), std::string::npos) << far;
  EXPECT_EQ(Refusal(Scale(EditOp::kTimeScale, 10.0, {1.5, 1.6}), take), "");
  // A take too long for memory: 1e6 frames a second over 910 s of 1000 markers.
  const EditTake big{{0.0, 100.0}, 1e6, 1000.0};
  const std::string m = Refusal(Scale(EditOp::kTimeScale, 10.0, {1.0, 91.0}), big);
  EXPECT_NE(m.find("field 'factor': 10 would make the take run to 910 s at 1e+06 Hz"),
            std::string::npos)
      << m;
  // The take's span sets the grain: a range far narrower than the take is refused.
  take.span = {0.0, 1e12};
  EXPECT_NE(Refusal(Scale(EditOp::kTimeScale, 2.0, {1.5, 1.5 + 1e-4}), take), "");
}

// --- through the library -------------------------------------------------------------------

TakeRead Read(const std::string& path) {
  Result<TakeRead> r = ReadTake(path);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return r.ok() ? std::move(r).value() : TakeRead{};
}

// Every value of the take's tracks is finite or a gap (a whole row of NaN), and for a BVH
// every channel finite.
::testing::AssertionResult FiniteOutput(const Take& take) {
  for (const Track& t : take.tracks) {
    for (Eigen::Index r = 0; r < t.positions_mm.rows(); ++r) {
      const auto row = t.positions_mm.row(r);
      if (!row.allFinite() && !row.array().isNaN().all())
        return ::testing::AssertionFailure() << t.name << " row " << r << ": " << row;
    }
  }
  if (take.bvh && !take.bvh->motion.allFinite())
    return ::testing::AssertionFailure() << "a BVH channel is not finite";
  return ::testing::AssertionSuccess();
}

// One edit list applied as `mocap edit` applies it; Ok and the output checked, or the
// refusal. Never a crash.
Status RunList(const Take& take, const std::vector<MarkerMotions>& fitted,
               const std::vector<Edit>& edits) {
  std::vector<MarkerMotions> markers = fitted;
  tool::BvhEditTrail trail;
  double change = 0.0;
  for (const Edit& e : edits) {
    std::vector<std::string> warnings;
    double c = 0.0;
    if (Status s = tool::ApplyEditForBvh(e, take, &markers, &warnings, &trail, &c); !s.ok())
      return s;
    change += c;
  }
  Result<int64_t> count = tool::EditedFrameCount(take, markers, change);
  if (!count.ok()) return count.status();
  std::vector<std::string> warnings;
  Take out;
  if (take.bvh) {
    Result<Take> bvh =
        tool::EditedBvhOutput(edits, trail, take, fitted, markers, *count, &warnings);
    if (!bvh.ok()) return bvh.status();
    out = std::move(bvh).value();
  } else {
    out = tool::EditedTake(take, markers, *count, &warnings);
  }
  EXPECT_TRUE(FiniteOutput(out)) << tool::EditListText(edits);
  return Status::Ok();
}

// Log-uniform in [lo, hi].
double LogUniform(std::mt19937_64* rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  return std::exp(u(*rng));
}

// A random edit of `names` over the take's span: ranges from 1e-16 of the span to all of it,
// factors and durations from 1e-15 to 1e15, times near the range's ends, extreme shapes.
Edit RandomEdit(std::mt19937_64* rng, const std::vector<EditOp>& ops,
                const std::vector<std::string>& names, TimeRange span) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Edit e;
  e.op = ops[(*rng)() % ops.size()];
  e.markers = {names[(*rng)() % names.size()]};
  const double width = LogUniform(rng, 1e-16 * span.Width(), span.Width());
  e.range.start_s = span.start_s + u(*rng) * (span.Width() - width);
  e.range.end_s = e.range.start_s + width;
  const double x = u(*rng) < 0.3 ? LogUniform(rng, 1e-16, 1e-3) : u(*rng);
  e.time_s = e.range.start_s + (u(*rng) < 0.5 ? x : 1.0 - x) * width;
  // Up to the take 20 times as long: longer ones are accepted up to the memory bound
  // (CheckTakeSize), which sizes outputs far beyond a unit test's time.
  const double factor = std::min(LogUniform(rng, 1e-15, 1e15), 20.0 * span.Width() / width);
  if (e.op == EditOp::kTimeScale && u(*rng) < 0.3) {
    e.duration_s = factor * width;
  } else {
    e.factor = factor;
  }
  e.delta_mm = (u(*rng) - 0.5) * LogUniform(rng, 1e-6, 1e6);
  e.delta_mm_per_s = (u(*rng) - 0.5) * LogUniform(rng, 1e-6, 1e6);
  e.vector_mm = Eigen::Vector3d(u(*rng) - 0.5, u(*rng) - 0.5, u(*rng) - 0.5) * 200.0;
  e.axis = Eigen::Vector3d(u(*rng) - 0.5, u(*rng) - 0.5, u(*rng) + 0.1);
  e.angle_deg = (u(*rng) - 0.5) * 360.0;
  e.keep = u(*rng) < 0.5 ? Keep::kDuration : Keep::kVelocity;
  if (u(*rng) < 0.3) e.options.shape.k = u(*rng) < 0.5 ? 0.0 : LogUniform(rng, 1e-12, 1.0);
  if (u(*rng) < 0.3) e.options.correction_k = LogUniform(rng, 1e-12, 0.5);
  e.options.clamp = u(*rng) < 0.2;
  e.options.continuity = u(*rng) < 0.5 ? Continuity::kC1 : Continuity::kC2;
  return e;
}

struct RandomRunCounts {
  int refused_at_boundary = 0, refused_by_op = 0, applied = 0;
};

// `trials` random single edits (and pairs) on the take: each one the boundary accepts must
// apply without a crash or be refused by the op with a Status.
RandomRunCounts RandomRun(const Take& take, const std::vector<EditOp>& ops,
                          const std::vector<std::string>& names, int trials, uint64_t seed) {
  std::vector<std::string> warnings;
  Result<std::vector<MarkerMotions>> fitted =
      tool::FitTakeForEdits(take, FitOptions{}, "take", &warnings);
  EXPECT_TRUE(fitted.ok()) << fitted.status().message();
  RandomRunCounts counts;
  if (!fitted.ok()) return counts;
  std::mt19937_64 rng(seed);
  const TimeRange span{take.StartTime(), take.EndTime()};
  for (int i = 0; i < trials; ++i) {
    std::vector<Edit> edits = {RandomEdit(&rng, ops, names, span)};
    if (rng() % 4 == 0) edits.push_back(RandomEdit(&rng, ops, names, span));
    bool accepted = true;
    for (const Edit& e : edits) accepted = accepted && CheckEditBounds(e).ok();
    if (!accepted) {
      ++counts.refused_at_boundary;
      continue;
    }
    const Status s = RunList(take, *fitted, edits);
    ++(s.ok() ? counts.applied : counts.refused_by_op);
    EXPECT_FALSE(s.message().empty() && !s.ok());
  }
  std::printf("%d edit lists: %d refused at the boundary, %d refused by the op, %d applied\n",
              trials, counts.refused_at_boundary, counts.refused_by_op, counts.applied);
  return counts;
}

TEST(EditBoundsRandom, SampleTakeNeverCrashes) {
  const TakeRead read = Read(MOCAP_SOURCE_DIR "/data/sample_take.csv");
  const std::vector<EditOp> ops = {
      EditOp::kTemporalTranslate, EditOp::kSpatialTranslate,   EditOp::kReach,   EditOp::kTimeScale,
      EditOp::kArcLengthScale,    EditOp::kTimeArcLengthScale, EditOp::kVelocity};
  const RandomRunCounts c = RandomRun(read.take, ops, {"RHAND", "LASI", "TOOL"}, 400, 29);
  // Not vacuous: many edits pass the boundary and many of those apply.
  EXPECT_GT(c.applied, 40) << c.refused_at_boundary << " refused, " << c.refused_by_op
                           << " refused by the op";
  EXPECT_GT(c.refused_at_boundary, 40);
}

TEST(EditBoundsRandom, BvhNeverCrashes) {
  MOCAP_NEED_CAPTURE_DATA();
  const TakeRead read = Read(testing::CapturePath("cmu_131_01.bvh"));
  const std::vector<EditOp> ops = {EditOp::kSpatialTranslate, EditOp::kTimeScale, EditOp::kRotate,
                                   EditOp::kTemporalTranslate};
  const RandomRunCounts c = RandomRun(read.take, ops, {"LeftKnee", "RightElbow", "Hips"}, 120, 131);
  EXPECT_GT(c.applied, 10) << c.refused_at_boundary << " refused, " << c.refused_by_op
                           << " refused by the op";
}

// A BVH of 30 frames at the slowest rate a reader accepts (a frame every 1000 s, take/limits.h;
// a frame every 1e15 s, where doubles step by 0.125 s, is refused when read since), so clock
// readings far from the sample take's.
TEST(EditBoundsRandom, BvhFarFromZeroNeverCrashes) {
  MOCAP_NEED_CAPTURE_DATA();
  std::ifstream in(testing::CapturePath("cmu_131_01.bvh"));
  std::stringstream text;
  std::string line;
  int rows = -1;
  while (std::getline(in, line) && rows < 30) {
    if (line.rfind("Frames:", 0) == 0) {
      text << "Frames: 30\n";
      continue;
    }
    if (line.rfind("Frame Time:", 0) == 0) {
      text << "Frame Time: 1000\n";
      rows = 0;
      continue;
    }
    text << line << "\n";
    if (rows >= 0) ++rows;
  }
  const std::string path = ::testing::TempDir() + "/edit_bounds_far.bvh";
  std::ofstream(path) << text.str();
  const TakeRead read = Read(path);
  const std::vector<EditOp> ops = {EditOp::kTimeScale, EditOp::kTemporalTranslate,
                                   EditOp::kSpatialTranslate, EditOp::kRotate};
  const RandomRunCounts c = RandomRun(read.take, ops, {"LeftKnee", "Hips"}, 80, 15);
  EXPECT_GT(c.applied, 2) << c.refused_at_boundary << " refused, " << c.refused_by_op
                          << " refused by the op";
}

// ApplyEdit, the entry the CLI, Python's mocap.edit and the viewer's drags share, refuses
// the reproducers itself (an edit built in code, never parsed) and changes nothing.
TEST(EditBounds, ApplyEditRefusesAndKeepsTheMarkers) {
  const TakeRead read = Read(MOCAP_SOURCE_DIR "/data/sample_take.csv");
  std::vector<std::string> warnings;
  Result<std::vector<MarkerMotions>> fitted =
      tool::FitTakeForEdits(read.take, FitOptions{}, "take", &warnings);
  ASSERT_TRUE(fitted.ok()) << fitted.status().message();
  std::vector<MarkerMotions> markers = *fitted;
  Edit narrow = AtTime(EditOp::kVelocity, 1.5 + 5e-16, {1.5, 1.5 + 1e-15});
  for (const Edit& e : {Scale(EditOp::kTimeScale, 1e-12, {1.5, 1.6}), narrow}) {
    const Status s = ApplyEdit(e, read.take.frame_rate_hz, &markers, &warnings);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.message().rfind("field '", 0), 0u) << s.message();
    for (size_t k = 0; k < markers.size(); ++k) {
      ASSERT_EQ(markers[k].pieces.size(), (*fitted)[k].pieces.size());
      for (size_t p = 0; p < markers[k].pieces.size(); ++p) {
        EXPECT_EQ(markers[k].pieces[p].graph().curve().knots(),
                  (*fitted)[k].pieces[p].graph().curve().knots());
      }
    }
  }
}

TEST(EditBounds, RotateOutsideTheTakeIsRefused) {
  MOCAP_NEED_CAPTURE_DATA();
  const TakeRead read = Read(testing::CapturePath("cmu_131_01.bvh"));
  Result<Skeleton> skeleton = SkeletonFromBvh(*read.take.bvh);
  ASSERT_TRUE(skeleton.ok());
  Edit e = AtTime(EditOp::kRotate, 100.5, {100, 101});
  e.markers = {"LeftKnee"};
  Eigen::VectorXd times(read.take.FrameCount());
  for (Eigen::Index k = 0; k < times.size(); ++k) times[k] = read.take.Time(k);
  BvhRecord record = *read.take.bvh;
  Result<SkeletonEditReport> r = ApplySkeletonEdit(e, *skeleton, times, &record);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("range_s [100, 101] s holds no frame of the take, which "
                                      "runs from 0 s to 8.27"),
            std::string::npos)
      << r.status().message();
}

}  // namespace
}  // namespace mocap
