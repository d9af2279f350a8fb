#include "fit/local_quadratic.h"

#include <Eigen/Dense>

namespace mocap::internal {

std::vector<double> QuadraticCenterWeights(int w, bool leave_out_center) {
  // weights = e0^T (X^T X)^-1 X^T for rows (1, k, k^2) of the samples used.
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  for (int k = -w; k <= w; ++k) {
    if (leave_out_center && k == 0) continue;
    const Eigen::Vector3d x(1.0, k, static_cast<double>(k) * k);
    normal += x * x.transpose();
  }
  const Eigen::Vector3d row = normal.ldlt().solve(Eigen::Vector3d::UnitX());
  std::vector<double> weights(static_cast<size_t>(2 * w + 1), 0.0);
  for (int k = -w; k <= w; ++k) {
    if (leave_out_center && k == 0) continue;
    weights[static_cast<size_t>(k + w)] = row.dot(Eigen::Vector3d(1.0, k, static_cast<double>(k) * k));
  }
  return weights;
}

}  // namespace mocap::internal
