// The jitter of a quaternion track, as fit/noise.h measures a marker's in mm: the local
// smoothness residual at sample i is the change of the relative rotation between frames,
// d2_i = log(q_i* q_{i+1}) - log(q_{i-1}* q_i) (rotation vectors in degrees, in the body
// frame of q_i). For white rotational noise of sigma degrees per axis it has standard
// deviation sqrt(6) sigma per axis, while a smooth rotation sampled fast contributes little
// (its angular acceleration times the frame interval squared). sigma = 1.4826 MAD(d2) /
// sqrt(6) per axis, then the median of the three axes (robust to spikes). Only three
// consecutive valid rows count.
#pragma once

#include <Eigen/Core>

namespace mocap {

struct RotationNoiseEstimate {
  double sigma_deg = 0.0;  // per axis of the rotation vector
  Eigen::Vector3d axis_sigma_deg = Eigen::Vector3d::Zero();
  long samples_used = 0;  // residuals that entered
};

// `quaternions_wxyz`: #frames by 4, (w, x, y, z), unit or not (normalised here), either
// sign; rows with a NaN are gaps.
RotationNoiseEstimate EstimateRotationNoise(const Eigen::MatrixX4d& quaternions_wxyz);

// The rotation vector (degrees) of the unit quaternion q, taken in the hemisphere w >= 0.
Eigen::Vector3d RotationVectorDeg(const Eigen::Vector4d& q_wxyz);

}  // namespace mocap
