// White-box tests of the fitting's sliding quadratic fits (libmocap/src/fit): the fixed
// weights and the running sums must give what a least-squares solve gives.
#include "fit/local_quadratic.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "portable_random.h"

namespace mocap::internal {
namespace {

// The value at times[k] of the least-squares quadratic through the values within w places.
double Direct(const std::vector<double>& t, const std::vector<double>& y, size_t k, int w) {
  const size_t lo = k >= static_cast<size_t>(w) ? k - w : 0, hi = std::min(y.size() - 1, k + w);
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (size_t j = lo; j <= hi; ++j) {
    const Eigen::Vector3d x(1.0, t[j] - t[k], (t[j] - t[k]) * (t[j] - t[k]));
    normal += x * x.transpose();
    rhs += x * y[j];
  }
  return normal.ldlt().solve(rhs)[0];
}

TEST(QuadraticCenterWeights, ReproduceQuadraticsAtTheCentre) {
  for (int w : {2, 4, 6, 50}) {
    for (bool leave_out : {false, true}) {
      const std::vector<double> c = QuadraticCenterWeights(w, leave_out);
      double value = 0, sum = 0;
      for (int k = -w; k <= w; ++k) {
        value += c[static_cast<size_t>(k + w)] * (3.0 - 2.0 * k + 0.5 * k * k);
        sum += c[static_cast<size_t>(k + w)];
      }
      EXPECT_NEAR(value, 3.0, 1e-12) << w;
      EXPECT_NEAR(sum, 1.0, 1e-12) << w;
      if (leave_out) EXPECT_EQ(c[static_cast<size_t>(w)], 0.0);
    }
  }
}

TEST(SmoothQuadratic, RunningSumsMatchTheSolveEverywhere) {
  // 5000 frames at 1000 Hz with a gap of 30 frames in the middle, values like a distance
  // travelled (large, growing) with noise: more than four re-seedings of the sums.
  std::mt19937_64 rng(11);
  ::mocap::testing::PortableNormal noise(0.0, 0.5);
  std::vector<double> t, y;
  for (int i = 0; i < 5030; ++i) {
    if (i >= 2500 && i < 2530) continue;
    t.push_back(i / 1000.0);
    y.push_back(500000.0 + 1300.0 * t.back() + noise(rng));
  }
  for (int w : {6, 50}) {
    const std::vector<double> s = SmoothQuadratic(t, y, w, 1e-3);
    ASSERT_EQ(s.size(), y.size());
    for (size_t k = 0; k < y.size(); ++k)
      ASSERT_NEAR(s[k], Direct(t, y, k, w), 1e-6) << "w " << w << " k " << k;
  }
}

TEST(SmoothQuadratic, KeepsAQuadraticExactly) {
  std::vector<double> t, y;
  for (int i = 0; i < 3000; ++i)
    t.push_back(i / 120.0), y.push_back(2.0 + 30.0 * t.back() - 4.0 * t.back() * t.back());
  const std::vector<double> s = SmoothQuadratic(t, y, 6, 1 / 120.0);
  for (size_t k = 0; k < y.size(); ++k) ASSERT_NEAR(s[k], y[k], 1e-7) << k;
}

}  // namespace
}  // namespace mocap::internal
