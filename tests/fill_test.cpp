// Gap fills (fill.h) on hand-made takes whose truth is known exactly: a rigid fill rebuilds
// a rigid body's marker exactly, a space-time fill reproduces motion a cubic can hold,
// handles stay bounded whatever the end velocities, and each method is refused where its
// premise fails (collinear or non-rigid partners, partners with gaps, end gaps without
// partners, gaps longer than the limit).
#include "mocap/clean/fill.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "mocap/clean/clean.h"
#include "mocap/clean/pca_fill.h"
#include "options_check.h"

namespace mocap {
namespace {

constexpr double kRate = 100.0;
constexpr int64_t kFrames = 400;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// A rigid body: a tumbling, travelling frame; `local` the marker's fixed coordinates in it.
Eigen::Vector3d BodyPoint(const Eigen::Vector3d& local, double t) {
  const Eigen::Matrix3d r =
      (Eigen::AngleAxisd(1.3 * t, Eigen::Vector3d(0.3, 0.5, 0.8).normalized()) *
       Eigen::AngleAxisd(0.4 * std::sin(2.0 * t), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Vector3d origin(300.0 * t, 150.0 * std::sin(1.5 * t), 900.0 + 40.0 * t * t);
  return r * local + origin;
}

Track BodyTrack(const std::string& name, const Eigen::Vector3d& local) {
  Track t;
  t.name = name;
  t.positions_mm.resize(kFrames, 3);
  for (int64_t i = 0; i < kFrames; ++i)
    t.positions_mm.row(i) = BodyPoint(local, static_cast<double>(i) / kRate).transpose();
  return t;
}

Take RigidBody() {
  Take take;
  take.frame_rate_hz = kRate;
  take.tracks.push_back(BodyTrack("target", {40, -20, 60}));
  take.tracks.push_back(BodyTrack("a", {0, 0, 0}));
  take.tracks.push_back(BodyTrack("b", {120, 10, -30}));
  take.tracks.push_back(BodyTrack("c", {-30, 140, 20}));
  take.tracks.push_back(BodyTrack("d", {20, 60, 110}));
  return take;
}

void Punch(Track* t, int64_t first, int64_t last) {
  for (int64_t i = first; i <= last; ++i) t->positions_mm.row(i).setConstant(kNaN);
}

double MaxError(const GapFill& f, const Track& truth) {
  double worst = 0.0;
  for (int64_t i = 0; i < f.rows.size(); ++i) {
    worst =
        std::max(worst, (f.positions_mm.row(i) - truth.positions_mm.row(f.rows.first + i)).norm());
  }
  return worst;
}

TEST(RigidFill, RebuildsAMarkerOfARigidBodyExactly) {
  const Take truth = RigidBody();
  Take take = truth;
  Punch(&take.tracks[0], 150, 189);  // 40 frames while the body tumbles
  const std::vector<GapFill> fills = FillGaps(take, 0, 0.1, 0.5).value();
  ASSERT_EQ(fills.size(), 1u);
  EXPECT_FALSE(fills[0].refused);
  EXPECT_EQ(fills[0].method, FillMethod::kRigid);
  EXPECT_EQ(fills[0].partners.size(), 4u);
  EXPECT_LT(MaxError(fills[0], truth.tracks[0]), 1e-6);
}

// The marker given apart from the take: the same fills as with it in the take, the
// partners read from the take; a marker of another length gets none.
TEST(RigidFill, AMarkerGivenApartFromTheTakeIsFilledAsInIt) {
  const Take truth = RigidBody();
  Take take = truth;
  Punch(&take.tracks[0], 150, 189);
  Track marker = take.tracks[0];
  const std::vector<GapFill> in_take = FillGaps(take, 0, 0.1, 0.5).value();
  const std::vector<GapFill> apart = FillGaps(truth, 0, marker, 0.1, 0.5).value();
  ASSERT_EQ(in_take.size(), 1u);
  ASSERT_EQ(apart.size(), 1u);
  EXPECT_EQ(apart[0].method, in_take[0].method);
  EXPECT_EQ(apart[0].partners, in_take[0].partners);
  EXPECT_EQ((apart[0].positions_mm - in_take[0].positions_mm).cwiseAbs().maxCoeff(), 0.0);
  marker.positions_mm.conservativeResize(kFrames - 1, 3);
  EXPECT_TRUE(FillGaps(truth, 0, marker, 0.1, 0.5).value().empty());
}

TEST(RigidFill, FillsGapsAtTheTakesEndsAndOnlyRigidly) {
  const Take truth = RigidBody();
  Take take = truth;
  Punch(&take.tracks[0], 0, 24);
  Punch(&take.tracks[0], kFrames - 30, kFrames - 1);
  const std::vector<GapFill> fills = FillGaps(take, 0, 0.1, 0.5).value();
  ASSERT_EQ(fills.size(), 2u);
  for (const GapFill& f : fills) {
    EXPECT_EQ(f.method, FillMethod::kRigid);
    EXPECT_LT(MaxError(f, truth.tracks[0]), 1e-6);
  }
  // Alone, the marker's end gaps are left: nothing is extrapolated.
  Take alone;
  alone.frame_rate_hz = kRate;
  alone.tracks.push_back(take.tracks[0]);
  const std::vector<GapFill> left = FillGaps(alone, 0, 0.1, 0.5).value();
  ASSERT_EQ(left.size(), 2u);
  EXPECT_TRUE(left[0].refused && left[1].refused);
}

TEST(RigidFill, PartnersWithAGapInsideOrCollinearOrNotMarkersAreNotUsed) {
  const Take truth = RigidBody();
  Take take = truth;
  Punch(&take.tracks[0], 150, 189);
  Punch(&take.tracks[1], 170, 171);         // a partner's own gap inside the target's
  take.tracks[2].kind = PointKind::kAngle;  // not a marker
  FillOptions no_pca;  // (the pca fill, which would compete on trials, is tested apart)
  no_pca.pca = false;
  std::vector<GapFill> fills = FillGaps(take, 0, 0.1, 0.5, no_pca).value();
  ASSERT_EQ(fills.size(), 1u);
  EXPECT_EQ(fills[0].method, FillMethod::kSpaceTime) << "only two partners remain";
  EXPECT_NE(fills[0].reason.find("fewer than 3"), std::string::npos) << fills[0].reason;

  // Three partners on one line carry no rotation.
  Take line = truth;
  line.tracks.resize(1);
  for (int k = 0; k < 3; ++k)
    line.tracks.push_back(BodyTrack("l" + std::to_string(k), {40.0 * k, 0, 0}));
  Punch(&line.tracks[0], 150, 189);
  fills = FillGaps(line, 0, 0.1, 0.5, no_pca).value();
  ASSERT_EQ(fills.size(), 1u);
  EXPECT_EQ(fills[0].method, FillMethod::kSpaceTime);
  EXPECT_NE(fills[0].reason.find("collinear"), std::string::npos) << fills[0].reason;
}

// The most rigid partners on one line (four along a shank), a slightly less rigid one off
// it: the set that carries the rotation is the off-line one with the most rigid of the line
// (it was refused as collinear, and the gap filled by space-time, before).
TEST(RigidFill, WhenTheMostRigidPartnersAreCollinearOneOffTheLineJoinsThem) {
  const Take truth = RigidBody();
  Take take = truth;
  take.tracks.resize(1);
  for (int k = 0; k < 4; ++k)
    take.tracks.push_back(BodyTrack("l" + std::to_string(k), {40.0 * k, 0, 0}));
  Track off = BodyTrack("off", {20, 90, 30});
  for (int64_t i = 0; i < kFrames; ++i)
    off.positions_mm(i, 2) += 0.05 * std::sin(0.7 * static_cast<double>(i));
  take.tracks.push_back(off);
  Punch(&take.tracks[0], 150, 189);
  const std::vector<GapFill> fills = FillGaps(take, 0, 0.1, 0.5).value();
  ASSERT_EQ(fills.size(), 1u);
  ASSERT_FALSE(fills[0].refused);
  EXPECT_EQ(fills[0].method, FillMethod::kRigid) << fills[0].reason;
  EXPECT_NE(std::find(fills[0].partners.begin(), fills[0].partners.end(), 5),
            fills[0].partners.end());
  EXPECT_LT(MaxError(fills[0], truth.tracks[0]),
            0.5);  // the off-line partner's 0.05 mm wobble, levered
}

TEST(RigidFill, MarkersThatMoveOnTheirOwnAreNotRigidPartners) {
  Take take = RigidBody();
  // The partners wobble against the target by tens of mm.
  for (size_t k = 1; k < take.tracks.size(); ++k) {
    for (int64_t i = 0; i < kFrames; ++i) {
      const double t = static_cast<double>(i) / kRate;
      take.tracks[k].positions_mm.row(i) +=
          30.0 * Eigen::RowVector3d(std::sin(7 * t + k), std::cos(5 * t + 2 * k), std::sin(3 * t));
    }
  }
  Punch(&take.tracks[0], 150, 189);
  FillOptions no_pca;
  no_pca.pca = false;
  const std::vector<GapFill> fills = FillGaps(take, 0, 0.1, 0.5, no_pca).value();
  ASSERT_EQ(fills.size(), 1u);
  EXPECT_EQ(fills[0].method, FillMethod::kSpaceTime);
  EXPECT_NE(fills[0].reason.find("not rigid"), std::string::npos) << fills[0].reason;
}

Take OneMarker(Eigen::Vector3d (*f)(double)) {
  Take take;
  take.frame_rate_hz = kRate;
  Track t;
  t.name = "m";
  t.positions_mm.resize(kFrames, 3);
  for (int64_t i = 0; i < kFrames; ++i)
    t.positions_mm.row(i) = f(static_cast<double>(i) / kRate).transpose();
  take.tracks.push_back(t);
  return take;
}

TEST(SpaceTimeFill, ReproducesAQuadraticMotionExactly) {
  // Local quadratics give exact positions and velocities at the ends, and a cubic Hermite
  // holds a quadratic.
  const Take truth = OneMarker([](double t) {
    return Eigen::Vector3d(100 + 800 * t, -200 + 300 * t - 250 * t * t, 1000 + 90 * t * t);
  });
  Take take = truth;
  Punch(&take.tracks[0], 100, 129);
  const std::vector<GapFill> fills = FillGaps(take, 0, 0.1, 0.5).value();
  ASSERT_EQ(fills.size(), 1u);
  EXPECT_EQ(fills[0].method, FillMethod::kSpaceTime);
  EXPECT_LT(MaxError(fills[0], truth.tracks[0]), 1e-6);
}

TEST(SpaceTimeFill, HandlesStayWithinTheChordWhateverTheEndVelocities) {
  // A fast oscillation whose phase makes the end velocities large and opposed across a gap
  // whose ends are close: a free Hermite would swing far out; the bounded one stays near.
  const Take truth =
      OneMarker([](double t) { return Eigen::Vector3d(2000 * std::sin(9 * t), 0, 1000); });
  Take take = truth;
  // sin(9t) peaks near t = 0.1745 + k 0.698: gap across the trough at t ~ 0.524 (row 52).
  Punch(&take.tracks[0], 40, 64);
  const std::vector<GapFill> fills = FillGaps(take, 0, 0.0, 0.5).value();
  ASSERT_EQ(fills.size(), 1u);
  ASSERT_FALSE(fills[0].refused);
  const Eigen::Vector3d a = truth.tracks[0].positions_mm.row(39).transpose(),
                        b = truth.tracks[0].positions_mm.row(65).transpose();
  const double chord = (b - a).norm();
  for (int64_t i = 0; i < fills[0].positions_mm.rows(); ++i) {
    // Every control point lies within one handle (<= chord) of the chord segment, a convex
    // set, so the curve does too.
    const Eigen::Vector3d p = fills[0].positions_mm.row(i).transpose();
    const double u = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    EXPECT_LE((p - (a + u * (b - a))).norm(), chord + 1e-6) << "row " << 40 + i;
  }
}

TEST(FillGaps, LeavesGapsLongerThanTheLimitAndFillsUpToIt) {
  const Take truth = RigidBody();
  Take take = truth;
  Punch(&take.tracks[0], 100, 150);  // 51 frames = 0.51 s
  Punch(&take.tracks[0], 200, 249);  // 50 frames = 0.50 s
  FillOptions no_donors;
  no_donors.rigid = false;
  no_donors.pca = false;
  const std::vector<GapFill> fills = FillGaps(take, 0, 0.1, 0.5, no_donors).value();
  ASSERT_EQ(fills.size(), 1u);
  EXPECT_EQ(fills[0].rows.first, 200);
  EXPECT_EQ(fills[0].rows.last, 249);
  // Donors fill up to max_donor_gap_s (2 s by default), and only donors past max_gap_s.
  const std::vector<GapFill> with_donors = FillGaps(take, 0, 0.1, 0.5).value();
  ASSERT_EQ(with_donors.size(), 2u);
  EXPECT_NE(with_donors[0].method, FillMethod::kSpaceTime);
  EXPECT_LT(MaxError(with_donors[0], truth.tracks[0]), 1e-6);
  FillOptions short_reach;
  short_reach.max_donor_gap_s = 0.5;
  EXPECT_EQ(FillGaps(take, 0, 0.1, 0.5, short_reach).value().size(), 1u);
}

TEST(FillGaps, NothingForANonMarkerPoint) {
  Take take = RigidBody();
  Punch(&take.tracks[0], 150, 160);
  take.tracks[0].kind = PointKind::kMoment;
  EXPECT_TRUE(FillGaps(take, 0, 0.1, 0.5).value().empty());
}

// A short fill that its neighbours' quadratic calls a spike is not used: where the partners
// jolt in the gap's frame, the rigid fill carries the jolt; with the marker's spike threshold
// given, the space-time fill takes the gap. Where the rigid fill does not stand out it stays.
TEST(FillGaps, AShortFillThatWouldStandOutAsASpikeGivesWayToTheNext) {
  const Take truth = RigidBody();
  Take take = truth;
  Punch(&take.tracks[0], 200, 200);
  FillOptions checked;
  checked.spike_threshold_mm = 5.0;
  const std::vector<GapFill> clean_body = FillGaps(take, 0, 0.1, 0.5, checked).value();
  ASSERT_EQ(clean_body.size(), 1u);
  EXPECT_EQ(clean_body[0].method, FillMethod::kRigid);
  EXPECT_LT(MaxError(clean_body[0], truth.tracks[0]), 1e-6);

  for (size_t j = 1; j < take.tracks.size(); ++j) take.tracks[j].positions_mm(200, 0) += 30.0;
  const std::vector<GapFill> unchecked = FillGaps(take, 0, 0.1, 0.5).value();
  ASSERT_EQ(unchecked.size(), 1u);
  EXPECT_EQ(unchecked[0].method, FillMethod::kRigid);
  EXPECT_NEAR(MaxError(unchecked[0], truth.tracks[0]), 30.0, 1e-6);
  const std::vector<GapFill> fills = FillGaps(take, 0, 0.1, 0.5, checked).value();
  ASSERT_EQ(fills.size(), 1u);
  EXPECT_EQ(fills[0].method, FillMethod::kSpaceTime);
  EXPECT_NE(fills[0].reason.find("stand out as a spike"), std::string::npos) << fills[0].reason;
  EXPECT_LT(MaxError(fills[0], truth.tracks[0]), 1.0);
  // Gaps longer than kSpikeCheckRows are not checked.
  Punch(&take.tracks[0], 200 - kSpikeCheckRows, 200);
  const std::vector<GapFill> longer = FillGaps(take, 0, 0.1, 0.5, checked).value();
  ASSERT_EQ(longer.size(), 1u);
  EXPECT_EQ(longer[0].method, FillMethod::kRigid);
}

// The PCA fill (pca_fill.h) alone: a rigid body's marker is a linear function of its
// donors' coordinates about their centroid (rotation entries), which the model holds.
// The model alone: a target that is a fixed linear function of its donors (here the mean of
// two donors plus an offset, over a seeded random motion) is predicted to 1e-9 mm at a frame
// it did not learn from; too few rows, or no donor, is refused.
TEST(PcaModel, PredictsATargetThatIsALinearFunctionOfItsDonors) {
  std::mt19937_64 rng(30);
  std::uniform_real_distribution<double> u(-200.0, 200.0);
  const auto row = [&](double a, double b, double c) {
    Eigen::VectorXd r(9);
    r << a, b, c, 1.3 * a + 40.0, -0.5 * b + 7.0, c + 100.0, 0, 0, 0;
    r.tail<3>() = 0.5 * (r.segment<3>(0) + r.segment<3>(3)) + Eigen::Vector3d(10, -20, 30);
    return r;
  };
  Eigen::MatrixXd samples(40, 9);
  for (int i = 0; i < 40; ++i) samples.row(i) = row(u(rng), u(rng), u(rng)).transpose();
  const Result<PcaModel> model = PcaModel::Learn(samples, Eigen::VectorXd::Ones(40));
  ASSERT_TRUE(model.ok()) << model.status().message();
  const Eigen::VectorXd unseen = row(55.0, -12.5, 160.0);
  EXPECT_LT((model->Predict(unseen.head(6)) - unseen.tail<3>()).norm(), 1e-9);
  EXPECT_FALSE(PcaModel::Learn(samples.topRows(1), Eigen::VectorXd::Ones(1)).ok());
  EXPECT_FALSE(PcaModel::Learn(samples.rightCols(3), Eigen::VectorXd::Ones(40)).ok());
  PcaModelOptions bad;
  bad.variance_kept = 0.0;
  EXPECT_FALSE(bad.Validate().ok());
}

TEST(PcaFill, RebuildsAMarkerOfARigidBodyExactly) {
  const Take truth = RigidBody();
  Take take = truth;
  Punch(&take.tracks[0], 150, 189);
  Punch(&take.tracks[0], 0, 19);  // and at the take's start, from one side
  FillOptions pca_only;
  pca_only.rigid = false;
  pca_only.space_time = false;
  const std::vector<GapFill> fills = FillGaps(take, 0, 0.1, 0.5, pca_only).value();
  ASSERT_EQ(fills.size(), 2u);
  for (const GapFill& f : fills) {
    ASSERT_FALSE(f.refused) << f.reason;
    EXPECT_EQ(f.method, FillMethod::kPca);
    EXPECT_EQ(f.partners.size(), 4u);
    EXPECT_LT(MaxError(f, truth.tracks[0]), 1e-6);
    // Redone on the marker's own samples it is as exact: the expected error says so.
    EXPECT_LT(f.expected_error_mm, 1e-6);
  }
}

// A point computed from the marker (here at a fixed offset from it, as a virtual marker or
// a joint centre is) predicts it perfectly where the marker is gapped and it is not: it is
// never the marker's donor, rigid or pca, though it is the most rigid of all.
TEST(PcaFill, APointComputedFromTheMarkerIsNeverItsDonor) {
  Take take = RigidBody();
  for (size_t k = 1; k < take.tracks.size(); ++k) {  // the body is soft: the donors wobble
    for (int64_t i = 0; i < kFrames; ++i)
      take.tracks[k].positions_mm(i, 1) += 3.0 * std::sin(0.05 * static_cast<double>(i) + k);
  }
  Track derived = take.tracks[0];
  derived.name = "target_virtual";
  derived.positions_mm.rowwise() += Eigen::RowVector3d(25.0, -10.0, 5.0);
  take.tracks.push_back(derived);
  const int derived_index = static_cast<int>(take.tracks.size()) - 1;
  Punch(&take.tracks[0], 150, 189);
  for (bool rigid : {true, false}) {
    FillOptions o;
    o.rigid = rigid;
    o.space_time = false;
    const std::vector<GapFill> fills = FillGaps(take, 0, 0.1, 0.5, o).value();
    ASSERT_EQ(fills.size(), 1u);
    ASSERT_FALSE(fills[0].refused) << fills[0].reason;
    EXPECT_EQ(std::count(fills[0].partners.begin(), fills[0].partners.end(), derived_index), 0)
        << FillMethodName(fills[0].method);
  }
}

// The rigid fill meets the marker's own motion at both ends without a step in position or
// velocity, also where the marker slides on its partners (skin on bone: a 5 mm sine of
// period 1 s in the partners' frame), which the fill cannot know inside the gap. At each
// end, the fill's first two rows continued back one row should land on the captured
// sample (position), and their difference equal the captured one (velocity), up to what
// the construction allows: the fill's ends follow the least-squares line through the
// marker's nearest kLocalFrames = 10 coordinates in the partners' frame, which misses a
// motion of second derivative at most M (mm/row^2) by at most M n^2 / 2 in value and M n
// in rate (n = 10: Taylor's remainder), plus the captured motion's own change of rate
// over a row (its largest second difference next to the gap, D).
TEST(RigidFill, JoinsTheMarkersMotionWithoutAStepInPositionOrVelocity) {
  Take take = RigidBody();
  const double amplitude = 5.0, omega = 2.0 * 3.14159265358979 / kRate;  // rad per row
  for (int64_t i = 0; i < kFrames; ++i) {
    const double t = static_cast<double>(i) / kRate;
    const Eigen::Vector3d local =
        Eigen::Vector3d(40, -20, 60) + amplitude * Eigen::Vector3d(std::sin(omega * i), 0, 0);
    take.tracks[0].positions_mm.row(i) = BodyPoint(local, t).transpose();
  }
  const Track truth = take.tracks[0];
  Punch(&take.tracks[0], 150, 189);
  FillOptions rigid_only;
  rigid_only.pca = false;
  rigid_only.space_time = false;
  const std::vector<GapFill> fills = FillGaps(take, 0, 0.1, 0.5, rigid_only).value();
  ASSERT_EQ(fills.size(), 1u);
  ASSERT_EQ(fills[0].method, FillMethod::kRigid) << fills[0].reason;
  const Eigen::MatrixX3d& f = fills[0].positions_mm;
  const int64_t n = 10, last = f.rows() - 1;
  const double m = amplitude * omega * omega;
  auto p = [&](int64_t r) { return Eigen::Vector3d(truth.positions_mm.row(r).transpose()); };
  double d = 0.0;
  for (int64_t r = 150 - 12; r <= 189 + 12; ++r) {
    if (r > 150 - 2 && r < 189 + 2) continue;
    d = std::max(d, (p(r + 1) - 2 * p(r) + p(r - 1)).norm());
  }
  const double position_bound = m * n * n / 2.0 + 2.0 * d, velocity_bound = m * n + 2.0 * d;
  const Eigen::Vector3d f0 = f.row(0).transpose(), f1 = f.row(1).transpose();
  const Eigen::Vector3d g0 = f.row(last).transpose(), g1 = f.row(last - 1).transpose();
  EXPECT_LE((2 * f0 - f1 - p(149)).norm(), position_bound);
  EXPECT_LE(((f1 - f0) - (p(149) - p(148))).norm(), velocity_bound);
  EXPECT_LE((2 * g0 - g1 - p(190)).norm(), position_bound);
  EXPECT_LE(((g0 - g1) - (p(191) - p(190))).norm(), velocity_bound);
  // The bounds are far below what a step would be: the marker's motion per row here.
  EXPECT_LT(velocity_bound, 0.5 * (p(150) - p(149)).norm());
}

TEST(FillOptionsTest, ValidateNamesTheFieldOutOfRange) {
  using O = FillOptions;
  testing::ExpectEachRejectedByName<O>({
      {[](O* o) { o->max_gap_s = -1.0; }, "max_gap_s"},
      {[](O* o) { o->min_partners = 2; }, "min_partners"},
      {[](O* o) { o->max_partners = 2; }, "max_partners"},
      {[](O* o) { o->context_min_frames = 0; }, "context_min_frames"},
      {[](O* o) { o->context_max_frames = 5; }, "context_max_frames"},
      {[](O* o) { o->max_local_rms_mm = 0.0; }, "max_local_rms_mm"},
      {[](O* o) { o->min_spread_mm = -1.0; }, "min_spread_mm"},
      {[](O* o) { o->end_frames = 0; }, "end_frames"},
      {[](O* o) { o->handle_chord_factor = 0.0; }, "handle_chord_factor"},
      {[](O* o) { o->trials_per_side = 0; }, "trials_per_side"},
      {[](O* o) { o->trials_per_side = 21; }, "trials_per_side"},
      {[](O* o) { o->spike_threshold_mm = 0.0; }, "spike_threshold_mm"},
      {[](O* o) { o->spike_threshold_mm = std::numeric_limits<double>::infinity(); },
       "spike_threshold_mm"},
      {[](O* o) { o->max_donor_gap_s = -1.0; }, "max_donor_gap_s"},
      {[](O* o) { o->pca_max_donors = 2; }, "pca_max_donors"},
      {[](O* o) { o->pca_window_s = -1.0; }, "pca_window_s"},
      {[](O* o) { o->pca_time_sigma_s = std::numeric_limits<double>::infinity(); },
       "pca_time_sigma_s"},
      {[](O* o) { o->pca_model.variance_kept = 0.0; }, "variance_kept"},
      {[](O* o) { o->derived_spread_mm = -1.0; }, "derived_spread_mm"},
      {[](O* o) { o->low_confidence_mm = std::numeric_limits<double>::quiet_NaN(); },
       "low_confidence_mm"},
  });
  // FillGaps refuses them, naming the field, and so does the cleanup.
  FillOptions bad;
  bad.end_frames = 0;
  Take take = RigidBody();
  Punch(&take.tracks[0], 150, 189);
  EXPECT_EQ(FillGaps(take, 0, 0.1, 0.5, bad).status().message(), bad.Validate().message());
  CleanOptions clean;
  clean.fill.end_frames = 0;
  EXPECT_NE(clean.Validate().message().find("end_frames"), std::string::npos);
}

}  // namespace
}  // namespace mocap
