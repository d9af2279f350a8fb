// A rotation motion: R(t) = Q(A⁻¹(S(t))) with S in degrees, its angular velocity, and the
// paper's timing tools on it exactly as on a marker's S (edit/rotation_edit.h).
#include "mocap/skeleton/rotation_motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mocap/edit/rotation_edit.h"
#include "random_motion.h"

namespace mocap {
namespace {

using testing::Ok;

constexpr double kPi = 3.14159265358979323846;

// A smooth rotation path (keys along a wobbling axis, C1 handles) and S a monotone cubic in
// time over [0, 10] s from 10 % to 85 % of its angle, refined at a few knots.
RotationMotion WobblingMotion() {
  std::vector<Eigen::Vector4d> keys, tangents;
  const int n = 8;
  for (int i = 0; i <= n; ++i) {
    const double a = 0.35 * i;
    const Eigen::Vector3d axis(std::cos(0.7 * a), 0.4 * std::sin(a), 1.0);
    const double angle = 0.6 * a;  // radians; keys every 0.21 rad ~ 12 degrees
    keys.push_back(ToWxyz(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()))));
  }
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector4d& prev = keys[static_cast<size_t>(std::max(i - 1, 0))];
    const Eigen::Vector4d& next = keys[static_cast<size_t>(std::min(i + 1, n))];
    tangents.push_back((next - prev) / (i == 0 || i == n ? 1.0 : 2.0));
  }
  std::vector<Bezier4> segments;
  for (int i = 0; i < n; ++i) {
    const size_t a = static_cast<size_t>(i), b = a + 1;
    segments.push_back(
        Bezier4{{keys[a], keys[a] + tangents[a] / 3.0, keys[b] - tangents[b] / 3.0, keys[b]}});
  }
  RotationPath path = Ok(RotationPath::Create(PiecewiseBezier4(segments)));
  const double l = path.LengthDeg();
  const Bezier1 cubic{{0.1 * l, 0.3 * l, 0.5 * l, 0.85 * l}};
  const PiecewiseBezier1 s = PiecewiseBezier1({0.0, 10.0}, {cubic}).Refined({1.3, 4.4, 7.9});
  return Ok(RotationMotion::Create(std::move(path), Ok(MotionGraph::FromCurve(s))));
}

TEST(RotationMotion, OrientationIsThePathAtTheGraphsAngle) {
  const RotationMotion m = WobblingMotion();
  for (double t : {0.0, 2.5, 6.1, 10.0}) {
    const Eigen::Quaterniond r = m.Orientation(t);
    const Eigen::Quaterniond q = m.path().OrientationAtAngle(m.graph().Distance(t));
    EXPECT_LT(RotationAngleDeg(ToWxyz(r), ToWxyz(q)), 1e-12);
    EXPECT_NEAR(r.norm(), 1.0, 1e-14);
  }
  // The angle turned between two times along the path is S's difference.
  EXPECT_NEAR(m.path().AngleDeg(m.path().ToCurveParameter(m.PathParameter(7.0))) -
                  m.path().AngleDeg(m.path().ToCurveParameter(m.PathParameter(3.0))),
              m.graph().Distance(7.0) - m.graph().Distance(3.0), 1e-9);
}

TEST(RotationMotion, AngularVelocityMatchesFiniteDifferencesOfTheOrientation) {
  const RotationMotion m = WobblingMotion();
  for (double t : {0.7, 3.3, 5.0, 8.8}) {
    const double h = 1e-5;
    // ω = 2 dq/dt q* (world frame), from a central difference of R(t).
    const Eigen::Quaterniond a = m.Orientation(t - h), b = m.Orientation(t + h),
                             q = m.Orientation(t);
    Eigen::Vector4d bw = ToWxyz(b);
    if (bw.dot(ToWxyz(a)) < 0) bw = -bw;
    const Eigen::Quaterniond dq = ToQuaternion((bw - ToWxyz(a)) / (2 * h));
    const Eigen::Vector3d omega_deg = (dq * q.conjugate()).vec() * 2.0 * 180.0 / kPi;
    const Eigen::Vector3d w = m.AngularVelocityDegPerS(t);
    EXPECT_LT((w - omega_deg).norm(), 1e-5 * omega_deg.norm()) << t;
    EXPECT_NEAR(w.norm(), m.graph().Velocity(t), 1e-9 * w.norm());
  }
  EXPECT_EQ(m.AngularVelocityDegPerS(-1.0), Eigen::Vector3d::Zero());  // at rest before
}

TEST(RotationMotion, RefusesAGraphThatTurnsPastThePath) {
  const RotationMotion m = WobblingMotion();
  const PiecewiseBezier1 s({0.0, 1.0}, {Bezier1{{0.0, 1.0, 2.0, m.path().LengthDeg() + 1.0}}});
  const Result<RotationMotion> r =
      RotationMotion::Create(m.shared_path(), Ok(MotionGraph::FromCurve(s)));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("degrees"), std::string::npos) << r.status().message();
}

double MaxDifference(const MotionGraph& a, const MotionGraph& b, double t0, double t1) {
  double worst = 0;
  for (int i = 0; i <= 2000; ++i) {
    const double t = t0 + (t1 - t0) * i / 2000.0;
    worst = std::max(worst, std::abs(a.Distance(t) - b.Distance(t)));
  }
  return worst;
}

TEST(RotationEdits, TemporalTranslationTurnsTheOrientationAlongThePathByDelta) {
  const RotationMotion m = WobblingMotion();
  const TimeRange r{2.0, 7.0};
  for (Continuity c : {Continuity::kC1, Continuity::kC2}) {
    EditOptions o;
    o.continuity = c;
    for (double delta : {9.0, -6.0}) {
      const double t = 4.6;
      const RotationMotion e = Ok(TemporalTranslate(m, t, delta, r, o));
      EXPECT_NEAR(e.graph().Distance(t), m.graph().Distance(t) + delta, 1e-9);
      // The orientation at t is the path's at delta degrees further.
      const Eigen::Vector4d goal =
          ToWxyz(m.path().OrientationAtAngle(m.graph().Distance(t) + delta));
      EXPECT_LT(RotationAngleDeg(ToWxyz(e.Orientation(t)), goal), 1e-9);
      // Nothing outside the range changes.
      EXPECT_LT(MaxDifference(m.graph(), e.graph(), 0.0, r.start_s), 1e-12);
      EXPECT_LT(MaxDifference(m.graph(), e.graph(), r.end_s, 10.0), 1e-12);
      for (double tt : {0.5, 1.9, 7.1, 9.5})
        EXPECT_LT(RotationAngleDeg(ToWxyz(e.Orientation(tt)), ToWxyz(m.Orientation(tt))), 1e-9);
      EXPECT_EQ(&e.path(), &m.path());  // the path is shared, not copied
      const RotationMotion back = Ok(TemporalTranslate(e, t, -delta, r, o));
      EXPECT_LT(MaxDifference(m.graph(), back.graph(), 0.0, 10.0), 1e-9);
    }
  }
  // Past the path's end: refused in degrees, with the allowed interval.
  const Result<RotationMotion> past = TemporalTranslate(m, 4.6, 1e4, r);
  ASSERT_FALSE(past.ok());
  EXPECT_NE(past.status().message().find("delta_deg = 10000"), std::string::npos)
      << past.status().message();
  EXPECT_NE(past.status().message().find("allowed: ["), std::string::npos);
}

TEST(RotationEdits, VelocityAndScaleToolsActOnSAsForMarkers) {
  const RotationMotion m = WobblingMotion();
  const TimeRange r{2.0, 7.0};
  const RotationMotion v = Ok(ChangeVelocity(m, 5.0, 4.0, r));
  EXPECT_NEAR(v.graph().Velocity(5.0), m.graph().Velocity(5.0) + 4.0, 1e-6);
  EXPECT_NEAR(v.graph().Distance(5.0), m.graph().Distance(5.0), 1e-9);
  EXPECT_NEAR(v.AngularVelocityDegPerS(5.0).norm(), m.graph().Velocity(5.0) + 4.0, 1e-6);
  const RotationMotion s = Ok(TimeScale(m, r, 1.5));
  EXPECT_NEAR(s.EndTime(), m.EndTime() + 0.5 * r.Width(), 1e-12);
  EXPECT_NEAR(s.graph().Distance(s.EndTime()), m.graph().Distance(m.EndTime()), 1e-9);
  const RotationMotion a = Ok(ArcLengthScale(m, r, 0.5));
  EXPECT_NEAR(a.graph().Distance(r.end_s) - a.graph().Distance(r.start_s),
              0.5 * (m.graph().Distance(r.end_s) - m.graph().Distance(r.start_s)), 1e-9);
  const RotationMotion b = Ok(TimeArcLengthScale(m, r, 0.8));
  EXPECT_NEAR(b.EndTime(), m.EndTime() - 0.2 * r.Width(), 1e-12);
  // The same S as the graph functions give for the path's angle.
  const MotionGraph g = Ok(TimeScaleGraph(m.graph(), {m.path().LengthDeg(), "deg"}, r, 1.5));
  EXPECT_EQ(g.curve().knots(), s.graph().curve().knots());
}

}  // namespace
}  // namespace mocap
