// The jitter of a track, estimated from the data: for white noise of sigma per axis, the
// second difference x[i+1] - 2 x[i] + x[i-1] has standard deviation sqrt(6) sigma, while a
// smooth motion sampled fast contributes little. The median absolute deviation makes the
// estimate robust to spikes: sigma = 1.4826 MAD(d2) / sqrt(6), per axis, then the median of
// the three axes. Only second differences of three consecutive valid samples count; on
// long tracks at most 65,536 of them, spread evenly (the estimate's relative standard
// error is then about 0.5 %).
#pragma once

#include <Eigen/Core>

namespace mocap {

struct NoiseEstimate {
  double sigma_mm = 0.0;  // per axis
  Eigen::Vector3d axis_sigma_mm = Eigen::Vector3d::Zero();
  long samples_used = 0;  // second differences that entered
};

// `positions_mm`: #frames by 3; rows with a NaN are gaps.
NoiseEstimate EstimateNoise(const Eigen::MatrixX3d& positions_mm);

// The tolerance a max-error fit should use so that it does not follow the noise: the
// distance from a noisy sample to the true path exceeds k sigma with probability
// exp(-k^2 / 2) (2D Gaussian across the path), so k = sqrt(2 ln n) + 1 keeps the expected
// number of samples beyond it below one in e for n samples; never below 4 sigma, and never
// below `floor_mm`.
double AutomaticTolerance(double sigma_mm, long samples, double floor_mm = 0.05);

}  // namespace mocap
