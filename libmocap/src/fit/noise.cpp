#include "mocap/fit/noise.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mocap {
namespace {

constexpr Eigen::Index kMaxDifferences = 65536;

double Median(std::vector<double>* v) {
  if (v->empty()) return 0.0;
  const size_t mid = v->size() / 2;
  std::nth_element(v->begin(), v->begin() + static_cast<long>(mid), v->end());
  return (*v)[mid];
}

}  // namespace

NoiseEstimate EstimateNoise(const Eigen::MatrixX3d& p) {
  NoiseEstimate e;
  std::vector<double> d2[3];
  // Long tracks: every stride-th position, so that at most kMaxDifferences enter.
  const Eigen::Index stride =
      std::max<Eigen::Index>(1, (p.rows() + kMaxDifferences - 1) / kMaxDifferences);
  for (auto& d : d2) d.reserve(static_cast<size_t>(p.rows() / stride + 1));
  for (Eigen::Index i = 1; i + 1 < p.rows(); i += stride) {
    if (!p.row(i - 1).allFinite() || !p.row(i).allFinite() || !p.row(i + 1).allFinite()) continue;
    for (int a = 0; a < 3; ++a) d2[a].push_back(p(i + 1, a) - 2.0 * p(i, a) + p(i - 1, a));
  }
  e.samples_used = static_cast<long>(d2[0].size());
  if (e.samples_used == 0) return e;
  for (int a = 0; a < 3; ++a) {
    const double median = Median(&d2[a]);
    for (double& v : d2[a]) v = std::abs(v - median);
    e.axis_sigma_mm[a] = 1.4826 * Median(&d2[a]) / std::sqrt(6.0);
  }
  std::vector<double> axes = {e.axis_sigma_mm[0], e.axis_sigma_mm[1], e.axis_sigma_mm[2]};
  e.sigma_mm = Median(&axes);
  return e;
}

double AutomaticTolerance(double sigma_mm, long samples, double floor_mm) {
  const double k = std::max(4.0, std::sqrt(2.0 * std::log(std::max(2L, samples))) + 1.0);
  return std::max(floor_mm, k * sigma_mm);
}

}  // namespace mocap
