// A quaternion track fitted as a rotation motion: the jitter measured, the tolerance chosen
// from it, every sample's orientation R(t_k) within the tolerance, the fit nearer the truth
// than the samples, no sign flips across the hemisphere boundary; and, on the CMU BVH
// capture, a few joints' rotations (Euler angles turned into quaternions here, test-local).
#include "mocap/fit/fit_rotation.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>

#include "mocap/fit/rotation_noise.h"
#include "mocap/io/bvh.h"
#include "portable_random.h"
#include "random_motion.h"

namespace mocap {
namespace {

using testing::Ok;
using testing::PortableNormal;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRate = 120.0;        // Hz
constexpr double kSlack = 1.0 + 1e-9;  // "within the tolerance", to rounding

// A smooth axis-angle motion: the axis wobbles, the angle swings up to ~110 degrees.
Eigen::Quaterniond Truth(double t) {
  const Eigen::Vector3d axis(std::cos(0.8 * t), 0.5 * std::sin(1.3 * t), 1.0);
  const double angle = 1.9 * std::sin(1.1 * t) + 0.3 * t;
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

Eigen::Vector4d Perturbed(const Eigen::Quaterniond& q, const Eigen::Vector3d& noise_deg) {
  const double angle = noise_deg.norm() * kPi / 180.0;
  if (angle == 0.0) return ToWxyz(q);
  return ToWxyz(q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, noise_deg.normalized())));
}

struct Track {
  std::vector<double> times;
  Eigen::MatrixX4d q;
  std::vector<Eigen::Quaterniond> truth;
};

// `frames` at kRate of Truth with noise of sigma_deg per axis, the sign of each sample
// chosen at random (q and -q are the same rotation), and a gap of 12 frames.
Track NoisyTrack(int frames, double sigma_deg, uint64_t seed) {
  std::mt19937_64 rng(seed);
  PortableNormal normal(0.0, sigma_deg);
  Track track;
  track.q.resize(frames, 4);
  for (int i = 0; i < frames; ++i) {
    const double t = i / kRate;
    track.times.push_back(t);
    track.truth.push_back(Truth(t));
    Eigen::Vector4d q = Perturbed(Truth(t), Eigen::Vector3d(normal(rng), normal(rng), normal(rng)));
    if (rng() % 2) q = -q;
    track.q.row(i) = q.transpose();
    if (i >= 300 && i < 312) track.q.row(i).setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  return track;
}

TEST(RotationNoise, MeasuresTheJitterOfASmoothTrack) {
  for (double sigma : {0.1, 0.3, 1.0}) {
    const Track track = NoisyTrack(2000, sigma, 5);
    const RotationNoiseEstimate e = EstimateRotationNoise(track.q);
    EXPECT_NEAR(e.sigma_deg, sigma, 0.08 * sigma) << sigma;
    EXPECT_GT(e.samples_used, 1900);
  }
  EXPECT_NEAR(RotationVectorDeg(
                  ToWxyz(Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()))))
                  .y(),
              0.5 * 180.0 / kPi, 1e-12);
}

TEST(FitRotation, EverySampleIsWithinTheAutomaticToleranceAndNearerTheTruth) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const Track track = NoisyTrack(1200, 0.3, seed);
    const auto start = std::chrono::steady_clock::now();
    const RotationFit fit = Ok(FitRotation(track.times, track.q));
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const RotationFitReport& r = fit.report;
    EXPECT_NEAR(r.noise_sigma_deg, 0.3, 0.05);
    EXPECT_GT(r.tolerance_deg, 4 * 0.25);
    EXPECT_LT(r.tolerance_deg, 6 * 0.35);
    EXPECT_EQ(r.samples, 1188);
    EXPECT_GT(r.sign_flips, 100);  // about half the samples came with the other sign
    EXPECT_EQ(r.misses, 0);
    EXPECT_LE(r.max_error_deg, r.tolerance_deg * kSlack);
    EXPECT_LE(r.max_path_error_deg, r.tolerance_deg * kSlack);
    double fit_sq = 0.0, sample_sq = 0.0, worst = 0.0;
    int counted = 0;
    for (int i = 0; i < track.q.rows(); ++i) {
      const Eigen::Vector4d sample = track.q.row(i).transpose();
      const Eigen::Vector4d truth = ToWxyz(track.truth[static_cast<size_t>(i)]);
      const Eigen::Vector4d fitted =
          ToWxyz(fit.motion.Orientation(track.times[static_cast<size_t>(i)]));
      if (sample.allFinite()) {
        worst = std::max(worst, RotationAngleDeg(fitted, sample));
        sample_sq += std::pow(RotationAngleDeg(sample, truth), 2);
        fit_sq += std::pow(RotationAngleDeg(fitted, truth), 2);
        ++counted;
      } else {  // across the gap the fit still follows the truth closely
        EXPECT_LT(RotationAngleDeg(fitted, truth), 3.0) << "gap frame " << i;
      }
    }
    EXPECT_LE(worst, r.tolerance_deg * kSlack);
    const double fit_rms = std::sqrt(fit_sq / counted), sample_rms = std::sqrt(sample_sq / counted);
    EXPECT_LT(fit_rms, 0.8 * sample_rms);
    std::printf(
        "seed %d: sigma %.4f deg, tolerance %.3f deg, %d segments, %d keys, max error "
        "%.3f deg, RMS to truth %.3f (samples %.3f) deg, %d flips, %d pinned, %.1f ms\n",
        int(seed), r.noise_sigma_deg, r.tolerance_deg, r.segments, r.graph_keys, r.max_error_deg,
        fit_rms, sample_rms, r.sign_flips, r.pinned_samples, ms);
  }
}

TEST(FitRotation, ATrackAcrossTheHemisphereBoundaryDoesNotFlip) {
  // 400 degrees about a fixed axis in 2 s, each sample given with w >= 0: the quaternion
  // components jump where the rotation passes 180 degrees.
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, -0.5).normalized();
  std::vector<double> times;
  Eigen::MatrixX4d q(241, 4);
  for (int i = 0; i <= 240; ++i) {
    times.push_back(i / kRate);
    const double angle = (400.0 * i / 240.0) * kPi / 180.0;
    Eigen::Vector4d v = ToWxyz(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)));
    if (v[0] < 0) v = -v;
    q.row(i) = v.transpose();
  }
  RotationFitOptions o;
  o.tolerance_deg = 0.05;
  const RotationFit fit = Ok(FitRotation(times, q, o));
  EXPECT_GT(fit.report.sign_flips, 0);
  EXPECT_EQ(fit.report.misses, 0);
  EXPECT_NEAR(fit.motion.path().LengthDeg(), 400.0, 0.2);
  // Along the path: consecutive orientations close in R⁴, never the negative.
  Eigen::Vector4d prev = ToWxyz(fit.motion.Orientation(0.0));
  for (int k = 1; k <= 4000; ++k) {
    const Eigen::Vector4d now = ToWxyz(fit.motion.Orientation(2.0 * k / 4000.0));
    EXPECT_LT((now - prev).norm(), 0.01) << k;
    prev = now;
  }
  // The graph turns at the constant rate of 200 degrees per second.
  EXPECT_NEAR(fit.motion.graph().Velocity(1.0), 200.0, 1.0);
}

TEST(FitRotation, OptionsAndInputsAreChecked) {
  const Track track = NoisyTrack(50, 0.3, 1);
  RotationFitOptions o;
  o.tolerance_deg = -1.0;
  EXPECT_NE(FitRotation(track.times, track.q, o).status().message().find("tolerance_deg"),
            std::string::npos);
  o = {};
  o.graph_tolerance_fraction = 0.0;
  EXPECT_NE(
      FitRotation(track.times, track.q, o).status().message().find("graph_tolerance_fraction"),
      std::string::npos);
  std::vector<double> short_times(track.times.begin(), track.times.end() - 1);
  EXPECT_NE(FitRotation(short_times, track.q).status().message().find("49 times for 50"),
            std::string::npos);
  Eigen::MatrixX4d zero = track.q;
  zero.row(7).setZero();
  EXPECT_NE(FitRotation(track.times, zero).status().message().find("row 7"), std::string::npos);
}

// BVH Euler angles (degrees, the channel order of the joint) to a quaternion: the rotations
// composed in the order the channels are listed, R = R_1 R_2 R_3.
Eigen::Vector4d EulerToQuaternion(const BvhJoint& joint, const Eigen::RowVectorXd& row) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (size_t c = 0; c < joint.channels.size(); ++c) {
    const double v = row[joint.first_channel + static_cast<Eigen::Index>(c)] * kPi / 180.0;
    switch (joint.channels[c]) {
      case BvhChannel::kXrotation:
        q = q * Eigen::AngleAxisd(v, Eigen::Vector3d::UnitX());
        break;
      case BvhChannel::kYrotation:
        q = q * Eigen::AngleAxisd(v, Eigen::Vector3d::UnitY());
        break;
      case BvhChannel::kZrotation:
        q = q * Eigen::AngleAxisd(v, Eigen::Vector3d::UnitZ());
        break;
      default:
        break;
    }
  }
  return ToWxyz(q);
}

TEST(FitRotationOnCapture, CmuJointsAreWithinTheirToleranceAtEverySample) {
  const std::string file = "/work/shared/data/capture/cmu_131_01.bvh";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " is not here";
  const TakeRead read = Ok(ReadBvh(file));
  ASSERT_TRUE(read.take.bvh.has_value());
  const BvhRecord& bvh = *read.take.bvh;
  const Eigen::Index frames = bvh.motion.rows();
  std::vector<double> times;
  for (Eigen::Index i = 0; i < frames; ++i) times.push_back(read.take.Time(i));
  int fitted = 0;
  for (const BvhJoint& joint : bvh.joints) {
    const std::string& n = joint.name;
    if (n != "Hips" && n != "LeftHip" && n != "LeftKnee" && n != "RightShoulder" &&
        n != "RightElbow" && n != "Chest")
      continue;
    Eigen::MatrixX4d q(frames, 4);
    for (Eigen::Index i = 0; i < frames; ++i)
      q.row(i) = EulerToQuaternion(joint, bvh.motion.row(i)).transpose();
    const auto start = std::chrono::steady_clock::now();
    const RotationFit fit = Ok(FitRotation(times, q));
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const RotationFitReport& r = fit.report;
    EXPECT_EQ(r.misses, 0) << n;
    EXPECT_LE(r.max_error_deg, r.tolerance_deg * kSlack) << n;
    EXPECT_LT(r.segments, frames / 3) << n;  // the fit summarises the track
    std::printf(
        "%s: %lld frames, sigma %.4f deg, tolerance %.3f deg, path %.1f deg, %d segments, "
        "%d keys, max error %.3f deg, RMS %.3f deg, %d flips, %d pinned, %.1f ms\n",
        n.c_str(), static_cast<long long>(frames), r.noise_sigma_deg, r.tolerance_deg,
        fit.motion.path().LengthDeg(), r.segments, r.graph_keys, r.max_error_deg, r.rms_error_deg,
        r.sign_flips, r.pinned_samples, ms);
    ++fitted;
  }
  EXPECT_GE(fitted, 4);
}

}  // namespace
}  // namespace mocap
