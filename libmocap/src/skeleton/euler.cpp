#include "mocap/skeleton/euler.h"

#include <cmath>

#include "mocap/check.h"

namespace mocap {
namespace {

constexpr double kDegrees = 180.0 / M_PI;
// Below this cos(θ2/2) ∓ sin(θ2/2) the first and last axes line up (gimbal lock): only
// θ1 ± θ3 is known.
constexpr double kGimbalLockScale = 1e-12;

Eigen::Vector3d Axis(int a) { return Eigen::Vector3d::Unit(a); }

// +1 when (i, j, k) is a cyclic order (XYZ, YZX, ZXY), -1 otherwise: e_i × e_j = s e_k.
double Parity(int i, int j) { return (j - i + 3) % 3 == 1 ? 1.0 : -1.0; }

// `angle` moved by whole turns to lie within 180 of `near`.
double Nearest(double angle, double near) {
  return angle + 360.0 * std::round((near - angle) / 360.0);
}

Eigen::Vector3d NearestTurns(const Eigen::Vector3d& angles, const Eigen::Vector3d& near) {
  return {Nearest(angles[0], near[0]), Nearest(angles[1], near[1]), Nearest(angles[2], near[2])};
}

}  // namespace

std::string EulerOrder::Name() const {
  std::string name;
  for (int a : axes) name += static_cast<char>('X' + a);
  return name;
}

bool EulerOrder::IsValid() const {
  for (int a : axes) {
    if (a < 0 || a > 2) return false;
  }
  return axes[0] != axes[1] && axes[1] != axes[2] && axes[0] != axes[2];
}

std::array<EulerOrder, 6> AllEulerOrders() {
  return {EulerOrder{{0, 1, 2}}, EulerOrder{{0, 2, 1}}, EulerOrder{{1, 0, 2}},
          EulerOrder{{1, 2, 0}}, EulerOrder{{2, 0, 1}}, EulerOrder{{2, 1, 0}}};
}

Eigen::Quaterniond QuaternionFromEuler(const EulerOrder& order, const Eigen::Vector3d& angles_deg) {
  MOCAP_CHECK(order.IsValid(), "an Euler order of three distinct axes");
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int c = 0; c < 3; ++c) {
    q = q * Eigen::Quaterniond(Eigen::AngleAxisd(angles_deg[c] / kDegrees, Axis(order.axes[c])));
  }
  return q.normalized();
}

Eigen::Vector3d EulerFromQuaternion(const EulerOrder& order, const Eigen::Quaterniond& q,
                                    const Eigen::Vector3d& near_deg) {
  MOCAP_CHECK(order.IsValid(), "an Euler order of three distinct axes");
  const int i = order.axes[0], j = order.axes[1], k = order.axes[2];
  const double s = Parity(i, j);
  // In the basis (e_i, e_j, s e_k) quaternion units multiply as x, y, z do, and R(k, θ3) is
  // a turn by s θ3 about the third axis: the order is XYZ there. With half angles α, β, γ
  // of θ1, θ2, s θ3, the components (w, x, y, z) give
  //   w + y = (cos β + sin β) cos(α + γ),  x + z = (cos β + sin β) sin(α + γ),
  //   w - y = (cos β - sin β) cos(α - γ),  x - z = (cos β - sin β) sin(α - γ),
  // so α ± γ come from well-conditioned atan2s, and θ2 from the two scale factors.
  const Eigen::Quaterniond n = q.normalized();
  const double w = n.w(), x = n.vec()[i], y = n.vec()[j], z = s * n.vec()[k];
  const double plus = std::hypot(w + y, x + z);   // cos β + sin β, >= 0 for θ2 in [-90, 90]
  const double minus = std::hypot(w - y, x - z);  // cos β - sin β
  const double theta2 = std::atan2(0.5 * (plus * plus - minus * minus), plus * minus);
  double theta1 = 0.0, theta3 = 0.0;  // θ3 here is s θ3 until the end
  if (minus < kGimbalLockScale) {
    // θ2 = +90: only θ1 + s θ3 = 2 (α + γ) is known; θ3 keeps its value in near_deg.
    theta3 = s * near_deg[2] / kDegrees;
    theta1 = 2.0 * std::atan2(x + z, w + y) - theta3;
  } else if (plus < kGimbalLockScale) {
    // θ2 = -90: only θ1 - s θ3 = 2 (α - γ) is known.
    theta3 = s * near_deg[2] / kDegrees;
    theta1 = 2.0 * std::atan2(x - z, w - y) + theta3;
  } else {
    const double sum = std::atan2(x + z, w + y), difference = std::atan2(x - z, w - y);
    theta1 = sum + difference;
    theta3 = sum - difference;
  }
  theta3 *= s;
  const Eigen::Vector3d a =
      NearestTurns(Eigen::Vector3d(theta1, theta2, theta3) * kDegrees, near_deg);
  if (minus < kGimbalLockScale || plus < kGimbalLockScale) return a;
  const Eigen::Vector3d b =
      NearestTurns(Eigen::Vector3d(a[0] + 180.0, 180.0 - a[1], a[2] + 180.0), near_deg);
  return (b - near_deg).squaredNorm() < (a - near_deg).squaredNorm() ? b : a;
}

Eigen::Quaterniond SignNearest(const Eigen::Quaterniond& q, const Eigen::Quaterniond& previous) {
  if (q.dot(previous) >= 0.0) return q;
  return Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z());
}

void MakeSignsContinuous(std::vector<Eigen::Quaterniond>* rotations) {
  for (size_t f = 1; f < rotations->size(); ++f) {
    (*rotations)[f] = SignNearest((*rotations)[f], (*rotations)[f - 1]);
  }
}

}  // namespace mocap
