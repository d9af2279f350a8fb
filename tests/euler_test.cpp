// Euler angles <-> quaternions (skeleton/euler.h): round trips in all six orders on seeded
// random angles, near and at gimbal lock; unwrapping through ±180; sign continuity.
#include "mocap/skeleton/euler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>

#include "portable_random.h"

namespace mocap {
namespace {

constexpr double kAngleTolDeg = 1e-9;
constexpr double kRotationTol = 1e-12;  // quaternion components

using ::mocap::testing::PortableUniform;

// The rotation R(a1, θ1)·R(a2, θ2)·R(a3, θ3) by matrices, as the BVH reader composes it.
Eigen::Matrix3d MatrixFromEuler(const EulerOrder& order, const Eigen::Vector3d& deg) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (int c = 0; c < 3; ++c) {
    r = r * Eigen::AngleAxisd(deg[c] * M_PI / 180.0, Eigen::Vector3d::Unit(order.axes[c]))
                .toRotationMatrix();
  }
  return r;
}

double RotationDistance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
}

TEST(Euler, OrdersAreTheSixPermutations) {
  std::set<std::string> names;
  for (const EulerOrder& o : AllEulerOrders()) {
    EXPECT_TRUE(o.IsValid());
    names.insert(o.Name());
  }
  EXPECT_EQ(names, (std::set<std::string>{"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}));
  EXPECT_FALSE((EulerOrder{{2, 0, 2}}).IsValid());
}

TEST(Euler, QuaternionIsTheChannelProduct) {
  // By hand: Z 90 then X 90 sends x to y (the Z turn), and y to z.
  const Eigen::Quaterniond q = QuaternionFromEuler(EulerOrder{{2, 0, 1}}, {90, 90, 0});
  EXPECT_NEAR((q * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((q * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-15);
  std::mt19937_64 rng(7);
  const PortableUniform angle(-180.0, 180.0);
  for (const EulerOrder& o : AllEulerOrders()) {
    for (int n = 0; n < 200; ++n) {
      const Eigen::Vector3d a(angle(rng), angle(rng), angle(rng));
      EXPECT_LT((QuaternionFromEuler(o, a).toRotationMatrix() - MatrixFromEuler(o, a)).norm(),
                1e-14)
          << o.Name();
    }
  }
}

TEST(Euler, RoundTripInEveryOrder) {
  std::mt19937_64 rng(16);
  const PortableUniform angle(-180.0, 180.0), middle(-89.0, 89.0);
  for (const EulerOrder& o : AllEulerOrders()) {
    for (int n = 0; n < 2000; ++n) {
      const Eigen::Vector3d a(angle(rng), middle(rng), angle(rng));
      const Eigen::Quaterniond q = QuaternionFromEuler(o, a);
      // Near the triple (the previous frame's, a few degrees away) it comes back.
      const Eigen::Vector3d back = EulerFromQuaternion(o, q, a + Eigen::Vector3d(5, -5, 5));
      EXPECT_LT((back - a).cwiseAbs().maxCoeff(), kAngleTolDeg) << o.Name() << " " << a.transpose();
      // With no previous frame, the triple nearest zero: the same rotation.
      EXPECT_LT(RotationDistance(QuaternionFromEuler(o, EulerFromQuaternion(o, q)), q),
                kRotationTol);
      // Near any triple (unwrapped angles far from [-180, 180]) the same angles come back.
      const Eigen::Vector3d far = a + Eigen::Vector3d(720.0, -360.0, 1080.0);
      const Eigen::Vector3d near_far = EulerFromQuaternion(o, QuaternionFromEuler(o, a), far);
      EXPECT_LT((near_far - far).cwiseAbs().maxCoeff(), 1e-8) << o.Name();
    }
  }
}

TEST(Euler, NearAndAtGimbalLock) {
  std::mt19937_64 rng(3);
  const PortableUniform angle(-180.0, 180.0);
  for (const EulerOrder& o : AllEulerOrders()) {
    for (double m : {90.0 - 1e-3, 90.0 - 1e-6, 90.0, -90.0, -90.0 + 1e-7, 90.0 + 1e-5}) {
      for (int n = 0; n < 200; ++n) {
        const Eigen::Vector3d a(angle(rng), m, angle(rng));
        const Eigen::Quaterniond q = QuaternionFromEuler(o, a);
        // Near the previous frame's angles (a, a touch away) the triple is found again: the
        // rotation exactly, the angles as well as the lock allows.
        const Eigen::Vector3d back = EulerFromQuaternion(o, q, a + Eigen::Vector3d(0.1, 0, 0.1));
        EXPECT_LT(RotationDistance(QuaternionFromEuler(o, back), q), kRotationTol)
            << o.Name() << " " << m;
        if (std::abs(std::abs(m) - 90.0) >= 1e-3) {
          EXPECT_LT((back - a).cwiseAbs().maxCoeff(), 1e-6) << o.Name();
        }
        // At the lock itself, the last angle stays where it was asked to be.
        if (std::abs(m) == 90.0) {
          EXPECT_NEAR(back[2], a[2] + 0.1, 1e-9) << o.Name();
        }
      }
    }
  }
}

TEST(Euler, UnwrappingThroughAHalfTurnNeverJumps) {
  for (const EulerOrder& o : AllEulerOrders()) {
    Eigen::Vector3d previous(170.0, 20.0, -175.0);
    for (int f = 0; f < 400; ++f) {
      // The first and last angles sweep through ±180 twice, the middle one past ±90.
      const Eigen::Vector3d truth(170.0 + f * 1.7, 20.0 + f * 0.4, -175.0 - f * 2.3);
      const Eigen::Vector3d got = EulerFromQuaternion(o, QuaternionFromEuler(o, truth), previous);
      EXPECT_LT((got - previous).cwiseAbs().maxCoeff(), 10.0) << o.Name() << " frame " << f;
      EXPECT_LT(RotationDistance(QuaternionFromEuler(o, got), QuaternionFromEuler(o, truth)),
                kRotationTol * 10);
      previous = got;
    }
    // After 400 frames the angles went on past the turns, as the truth did (or its twin).
    EXPECT_GT(std::abs(previous[0] - 170.0), 360.0) << o.Name();
  }
}

TEST(Euler, SignContinuity) {
  std::vector<Eigen::Quaterniond> q;
  for (int f = 0; f < 100; ++f) {
    Eigen::Quaterniond r(Eigen::AngleAxisd(f * 0.1, Eigen::Vector3d(1, 2, 3).normalized()));
    if (f % 3 == 1) r.coeffs() = -r.coeffs();  // the same rotation, flipped
    q.push_back(r);
  }
  MakeSignsContinuous(&q);
  for (size_t f = 1; f < q.size(); ++f) {
    EXPECT_GT(q[f].dot(q[f - 1]), 0.0) << f;
    const Eigen::Quaterniond truth(
        Eigen::AngleAxisd(static_cast<double>(f) * 0.1, Eigen::Vector3d(1, 2, 3).normalized()));
    EXPECT_LT(RotationDistance(q[f], truth), kRotationTol);
  }
  const Eigen::Quaterniond a(1, 0, 0, 0), b(-0.9, 0.1, 0, 0);
  EXPECT_GT(SignNearest(b.normalized(), a).w(), 0.0);
}

}  // namespace
}  // namespace mocap
