// A joint's orientation track fitted as a rotation motion (skeleton/rotation_motion.h), the
// way FitTrack fits a marker (fit/fit.h): the tolerance chosen from the measured jitter, the
// path Q on S³ split at the worst sample until every sample is within the tolerance of it,
// then S from the samples' projected angles along Q, made non-decreasing, with the
// orientation guarantee angle(R(t_k), q_k) <= tolerance at the samples.
//
// 1. The samples are normalised and made sign-continuous: a sample whose quaternion faces
//    away from the previous valid one (q·q_prev < 0) is negated (the same rotation), so a
//    track that crosses the hemisphere boundary (w changing sign) does not flip.
// 2. Noise sigma (degrees per axis) from EstimateRotationNoise; the tolerance is
//    AutomaticTolerance(sigma, samples, tolerance_floor_deg) (fit/noise.h: the angle across
//    the path is a 2D Gaussian, so the same rule as for markers) unless given.
// 3. Q, Schneider-style in R⁴: joints and their tangents from local quadratic fits of the
//    rotation vectors around a sample (in the chart log(q_k* q)), or the sample itself where
//    that fit is further than the tolerance away; per segment the handle lengths by least
//    squares with chord-angle parameters and Newton reparameterisation; the error of a sample
//    is its angle to B(u_k)/|B(u_k)| at its parameter; a segment that misses (or whose
//    control points leave a hemisphere), or whose residuals do not look like noise (see
//    noise_test), is split at its worst sample.
// 4. S: the samples' angles A(u_k) along Q, smoothed by local quadratics in time (over
//    anchor_half_window samples each side), isotonic regression, FitGraph with keys at the
//    joints; where R(t_k) still misses the tolerance, the sample's own A(u_k) becomes a key
//    (its neighbours moved out of the way so S stays non-decreasing), for `guarantee_passes`.
//
// Gaps (NaN rows) are skipped: the path simply continues across them.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "mocap/skeleton/rotation_motion.h"
#include "mocap/status.h"

namespace mocap {

struct RotationFitOptions {
  // Every sample's orientation within this angle (degrees, > 0) of the path and of R(t_k);
  // empty (the default): automatic from the measured jitter.
  std::optional<double> tolerance_deg;
  // The automatic tolerance is never below this (degrees, >= 0).
  double tolerance_floor_deg = 0.01;
  // Half window (samples) of the local quadratic fits of joints and tangents (in [1, 1000]).
  int anchor_half_window = 4;
  // A segment is kept only when its residuals also look like noise: the mean square of its
  // m interior samples' angles at most 2 sigma² (1 + 2.5 / sqrt(m)) for the measured sigma,
  // as SegmentPath does for markers (so no systematic error hides below the tolerance).
  bool noise_test = true;
  // Newton reparameterisation passes per segment before a split (in [0, 20]).
  int max_reparameterizations = 2;
  // S within this fraction of the tolerance of the samples' angles along Q (in (0, 1]).
  double graph_tolerance_fraction = 0.5;
  // Passes of the orientation guarantee on S (in [0, 100]).
  int guarantee_passes = 8;

  // Ok, or kInvalidArgument naming the first field out of its range.
  Status Validate() const;
};

struct RotationFitReport {
  double noise_sigma_deg = 0.0;     // per axis, measured
  double tolerance_deg = 0.0;       // used
  int64_t samples = 0;              // valid samples fitted
  int sign_flips = 0;               // samples negated to keep the track sign-continuous
  int segments = 0;                 // of Q
  int graph_keys = 0;               // of S
  double max_path_error_deg = 0.0;  // largest angle from a sample to Q at its parameter
  double max_error_deg = 0.0;       // largest angle(R(t_k), q_k) of the motion
  double rms_error_deg = 0.0;       // root mean square of angle(R(t_k), q_k)
  int64_t misses = 0;               // samples with angle(R(t_k), q_k) > tolerance_deg
  int pinned_samples = 0;           // keys the guarantee added to S
};

struct RotationFit {
  RotationMotion motion;
  RotationFitReport report;
};

// `times_s`: one strictly increasing time per row; `quaternions_wxyz`: #frames by 4,
// (w, x, y, z), NaN rows gaps. Fails (kInvalidArgument) on mismatched sizes, times that do
// not increase, a row of zero norm, or fewer than two valid samples.
Result<RotationFit> FitRotation(const std::vector<double>& times_s,
                                const Eigen::MatrixX4d& quaternions_wxyz,
                                const RotationFitOptions& options = {});

}  // namespace mocap
