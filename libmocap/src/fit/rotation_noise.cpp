#include "mocap/fit/rotation_noise.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "mocap/skeleton/rotation_path.h"

namespace mocap {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  return v[m];
}

}  // namespace

Eigen::Vector3d RotationVectorDeg(const Eigen::Vector4d& q_wxyz) {
  const Eigen::Vector4d q = q_wxyz[0] < 0.0 ? Eigen::Vector4d(-q_wxyz) : q_wxyz;
  const Eigen::Vector3d v = q.tail<3>();
  const double s = v.norm();
  if (s == 0.0) return Eigen::Vector3d::Zero();
  const double angle = 2.0 * std::atan2(s, q[0]);  // in [0, pi]
  return v * (angle / s * kRadToDeg);
}

RotationNoiseEstimate EstimateRotationNoise(const Eigen::MatrixX4d& quaternions) {
  RotationNoiseEstimate out;
  const Eigen::Index n = quaternions.rows();
  auto row = [&](Eigen::Index i) { return Eigen::Vector4d(quaternions.row(i).transpose()); };
  auto valid = [&](Eigen::Index i) {
    const Eigen::Vector4d q = row(i);
    return q.allFinite() && q.norm() > 0.0;
  };
  // The relative rotation q_a* q_b as a rotation vector (degrees).
  auto relative = [&](const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
    const Eigen::Quaterniond r =
        ToQuaternion(a.normalized()).conjugate() * ToQuaternion(b.normalized());
    return RotationVectorDeg(ToWxyz(r));
  };
  std::vector<double> axis[3];
  for (Eigen::Index i = 1; i + 1 < n; ++i) {
    if (!valid(i - 1) || !valid(i) || !valid(i + 1)) continue;
    const Eigen::Vector3d d2 = relative(row(i), row(i + 1)) - relative(row(i - 1), row(i));
    for (int k = 0; k < 3; ++k) axis[k].push_back(d2[k]);
  }
  out.samples_used = static_cast<long>(axis[0].size());
  if (out.samples_used == 0) return out;
  for (int k = 0; k < 3; ++k) {
    const double median = Median(axis[k]);
    std::vector<double> abs(axis[k].size());
    for (size_t j = 0; j < abs.size(); ++j) abs[j] = std::abs(axis[k][j] - median);
    out.axis_sigma_deg[k] = 1.4826 * Median(abs) / std::sqrt(6.0);
  }
  std::vector<double> s{out.axis_sigma_deg[0], out.axis_sigma_deg[1], out.axis_sigma_deg[2]};
  out.sigma_deg = Median(s);
  return out;
}

}  // namespace mocap
