#include "mocap/fit/isotonic.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace mocap {
namespace {

TEST(IsotonicRegression, HandDerivedCases) {
  EXPECT_EQ(IsotonicRegression({1, 2, 3}), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(IsotonicRegression({3, 1}), (std::vector<double>{2, 2}));
  EXPECT_EQ(IsotonicRegression({1, 3, 2, 4}), (std::vector<double>{1, 2.5, 2.5, 4}));
  EXPECT_EQ(IsotonicRegression({4, 3, 2, 1}), (std::vector<double>{2.5, 2.5, 2.5, 2.5}));
  EXPECT_TRUE(IsotonicRegression({}).empty());
}

TEST(IsotonicRegression, NonDecreasingAndNoWorseThanAnyMonotoneNeighbour) {
  testing::Rng rng(21);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> y(200);
    double level = 0;
    for (double& v : y) v = (level += rng.Uniform(0, 1)) + rng.Uniform(-3, 3);
    const std::vector<double> fit = IsotonicRegression(y);
    double cost = 0;
    for (size_t i = 0; i < y.size(); ++i) {
      if (i > 0) EXPECT_GE(fit[i], fit[i - 1]);
      cost += (fit[i] - y[i]) * (fit[i] - y[i]);
    }
    // Least squares: nudging any block of the solution (kept monotone) costs more.
    for (int k = 0; k < 20; ++k) {
      std::vector<double> other = fit;
      const size_t i = static_cast<size_t>(rng.Uniform(0, 199.99));
      other[i] += rng.Uniform(-0.01, 0.01);
      bool monotone = true;
      for (size_t j = 1; j < other.size(); ++j) monotone = monotone && other[j] >= other[j - 1];
      if (!monotone) continue;
      double c = 0;
      for (size_t j = 0; j < y.size(); ++j) c += (other[j] - y[j]) * (other[j] - y[j]);
      EXPECT_GE(c, cost - 1e-9);
    }
  }
}

}  // namespace
}  // namespace mocap
