#include "fit/local_quadratic.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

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
    weights[static_cast<size_t>(k + w)] =
        row.dot(Eigen::Vector3d(1.0, k, static_cast<double>(k) * k));
  }
  return weights;
}

std::vector<double> SmoothQuadratic(const std::vector<double>& times, const std::vector<double>& s,
                                    int w, double step) {
  const size_t m = s.size();
  std::vector<double> smooth(s);
  if (w <= 0 || m < 3) return smooth;
  // A whole, evenly spaced window: the value at the centre is
  // (S4 T0 - S2 T2) / (N S4 - S2^2) with T0 = sum y_{j+k}, T2 = sum k^2 y_{j+k} (S2, S4
  // the sums of k^2, k^4, N = 2w + 1). T0, T1 = sum k y_{j+k} and T2 move from one centre
  // to the next in O(1); they are computed afresh every 1024 centres, relative to a base
  // value, so that rounding cannot build up.
  double s2 = 0, s4 = 0;
  for (int k = -w; k <= w; ++k) s2 += k * k, s4 += static_cast<double>(k) * k * k * k;
  const double denominator = (2 * w + 1) * s4 - s2 * s2;
  double t0 = 0, t1 = 0, t2 = 0, base = 0;
  int run = 0;  // centres since the sums were computed afresh; 0: not valid
  for (size_t k = 0; k < m; ++k) {
    const size_t lo = k >= static_cast<size_t>(w) ? k - static_cast<size_t>(w) : 0;
    const size_t hi = std::min(m - 1, k + static_cast<size_t>(w));
    if (hi - lo == static_cast<size_t>(2 * w) &&
        std::abs(times[hi] - times[lo] - 2 * w * step) < 1e-6 * step) {
      if (run == 0 || run == 1024) {
        base = s[k];
        t0 = t1 = t2 = 0;
        for (int j = -w; j <= w; ++j) {
          const double v = s[static_cast<size_t>(static_cast<long>(k) + j)] - base;
          t0 += v, t1 += j * v, t2 += static_cast<double>(j) * j * v;
        }
        run = 1;
      } else {
        // Re-centre on k, then drop the value at k - w - 1 and take in the one at k + w.
        t2 = t2 - 2 * t1 + t0;
        t1 = t1 - t0;
        const double out = s[k - static_cast<size_t>(w) - 1] - base,
                     in = s[k + static_cast<size_t>(w)] - base;
        t0 += in - out;
        t1 += w * in + (w + 1) * out;
        t2 += static_cast<double>(w) * w * in - static_cast<double>(w + 1) * (w + 1) * out;
        ++run;
      }
      smooth[k] = base + (s4 * t0 - s2 * t2) / denominator;
      continue;
    }
    run = 0;
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (size_t j = lo; j <= hi; ++j) {
      const double d = times[j] - times[k];
      const Eigen::Vector3d x(1.0, d, d * d);
      normal += x * x.transpose();
      rhs += x * s[j];
    }
    if (hi - lo >= 2) smooth[k] = normal.ldlt().solve(rhs)[0];
  }
  return smooth;
}

}  // namespace mocap::internal
