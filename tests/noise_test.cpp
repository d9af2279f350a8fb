#include "mocap/fit/noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "portable_random.h"

namespace mocap {
namespace {

Eigen::MatrixX3d NoisyWalk(double sigma, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  ::mocap::testing::PortableNormal noise(0.0, sigma);  // only its spread matters here
  Eigen::MatrixX3d p(n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = i / 120.0;
    p.row(i) << 1300 * t + noise(rng), 400 * std::sin(0.785 * t) + noise(rng),
        950 + 25 * std::sin(11.3 * t) + noise(rng);
  }
  return p;
}

TEST(EstimateNoise, RecoversSigmaFromAWalk) {
  for (double sigma : {0.2, 0.5, 2.0}) {
    const NoiseEstimate e = EstimateNoise(NoisyWalk(sigma, 5000, 1));
    EXPECT_NEAR(e.sigma_mm, sigma, 0.05 * sigma) << sigma;
    EXPECT_EQ(e.samples_used, 4998);
  }
}

TEST(EstimateNoise, IgnoresSpikesAndGaps) {
  Eigen::MatrixX3d p = NoisyWalk(0.5, 5000, 2);
  for (int i = 100; i < 5000; i += 97) p.row(i) += Eigen::RowVector3d(60, -40, 30);  // 1 % spikes
  for (int i = 2000; i < 2100; ++i) p.row(i).setConstant(NAN);
  EXPECT_NEAR(EstimateNoise(p).sigma_mm, 0.5, 0.05);
}

TEST(AutomaticTolerance, GrowsSlowlyWithTheSampleCount) {
  EXPECT_DOUBLE_EQ(AutomaticTolerance(0.5, 10), 2.0);  // the 4 sigma floor
  // 0.5 (sqrt(2 ln 72000) + 1) = 0.5 (4.72957 + 1), worked out by hand (ln 72000 = 11.18442).
  EXPECT_NEAR(AutomaticTolerance(0.5, 72000), 2.864786, 1e-6);
  EXPECT_DOUBLE_EQ(AutomaticTolerance(0.0, 1000), 0.05);  // never below the floor
}

}  // namespace
}  // namespace mocap
