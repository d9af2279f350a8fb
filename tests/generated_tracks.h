// Seeded synthetic tracks with known truth, for the fitting tests and benchmarks: the
// issue's walk-like marker, a reciprocating marker (reverses along a line), a marker that
// stands still and then moves, and a path with sharp turns (the marker slows to a stop at
// each corner, as a physical one must). Noise is Gaussian, `sigma_mm` per axis.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "mocap/take/take.h"
#include "portable_random.h"

namespace mocap::testing {

enum class TrackKind { kWalk, kReciprocating, kStationaryThenMoving, kSharpTurns };

inline const char* KindName(TrackKind kind) {
  switch (kind) {
    case TrackKind::kWalk:
      return "walk";
    case TrackKind::kReciprocating:
      return "reciprocating";
    case TrackKind::kStationaryThenMoving:
      return "stationary_then_moving";
    case TrackKind::kSharpTurns:
      return "sharp_turns";
  }
  return "?";
}

// The true position at time t (s), in mm.
inline Eigen::Vector3d TruePosition(TrackKind kind, double t) {
  constexpr double kPi = 3.14159265358979323846;
  switch (kind) {
    case TrackKind::kWalk:
      // Back and forth along x in a 25 m room at about 1.3 m/s, meandering in y, with a
      // 20 mm sway at 0.9 Hz and a 25 mm bob at 1.8 Hz.
      return {12500 * std::sin(1300.0 * t / 12500),
              400 * std::sin(2 * kPi * t / 8) + 20 * std::sin(2 * kPi * 0.9 * t),
              950 + 25 * std::sin(2 * kPi * 1.8 * t)};
    case TrackKind::kReciprocating:
      // A saw-like hand: 300 mm strokes along a slanted line, 0.8 Hz; at each end it
      // reverses, so the path has a cusp there.
      {
        const double x = 150 * std::sin(2 * kPi * 0.8 * t);
        return {400 + x, 200 + 0.5 * x, 1000 + 0.2 * x};
      }
    case TrackKind::kStationaryThenMoving:
      // Still for 3 s, then an arc that eases in over 0.5 s.
      {
        const double m = std::max(0.0, t - 3.0);
        const double ease = m < 0.5 ? m * m / 1.0 : m - 0.25;  // C1 at m = 0.5
        const double a = 0.8 * ease;
        return {100 + 500 * std::sin(a), 300 + 500 * (1 - std::cos(a)), 900 + 40 * std::sin(3 * a)};
      }
    case TrackKind::kSharpTurns:
      // A zigzag: 1.2 s legs between corners 400 mm apart, turning by 120 degrees; along
      // each leg a smooth start and stop (speed zero at the corners).
      {
        const double leg = 1.2;
        const int k = static_cast<int>(std::floor(t / leg));
        const double f = t / leg - k;
        const double w = f * f * f * (10 - 15 * f + 6 * f * f);  // quintic smoothstep
        auto corner = [](int i) {
          const double y = (i % 2 == 0) ? 0.0 : 346.4;
          return Eigen::Vector3d(200.0 * i, y, 800 + 10.0 * i);
        };
        return corner(k) + w * (corner(k + 1) - corner(k));
      }
  }
  return Eigen::Vector3d::Zero();
}

struct GeneratedTrack {
  Track noisy;
  Track truth;
  double rate_hz = 0.0;
};

inline GeneratedTrack Generate(TrackKind kind, double seconds, double rate_hz, double sigma_mm,
                               uint64_t seed) {
  const auto n = static_cast<Eigen::Index>(std::llround(seconds * rate_hz));
  GeneratedTrack g;
  g.rate_hz = rate_hz;
  g.noisy.name = g.truth.name = KindName(kind);
  g.truth.positions_mm.resize(n, 3);
  std::mt19937_64 rng(seed);
  ::mocap::testing::PortableNormal noise(0.0, 1.0);
  for (Eigen::Index i = 0; i < n; ++i)
    g.truth.positions_mm.row(i) = TruePosition(kind, static_cast<double>(i) / rate_hz);
  g.noisy.positions_mm = g.truth.positions_mm;
  if (sigma_mm > 0) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (int a = 0; a < 3; ++a) g.noisy.positions_mm(i, a) += sigma_mm * noise(rng);
    }
  }
  return g;
}

// A marker riding a rigid body that turns at 1.1 rad/s about a fixed tilted axis and travels
// 400 mm/s along x with a 100 mm sway in y, at 950 mm height: `local` is its place in the
// body. `frames` rows at `rate_hz` from time 0, named `name`, noise-free.
inline Track RigidBodyMarker(const std::string& name, const Eigen::Vector3d& local, int64_t frames,
                             double rate_hz = 100.0) {
  Track t;
  t.name = name;
  t.positions_mm.resize(frames, 3);
  for (int64_t i = 0; i < frames; ++i) {
    const double time = static_cast<double>(i) / rate_hz;
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(1.1 * time, Eigen::Vector3d(0.2, 0.6, 0.77).normalized())
            .toRotationMatrix();
    t.positions_mm.row(i) =
        (r * local + Eigen::Vector3d(400.0 * time, 100.0 * std::sin(2.0 * time), 950.0))
            .transpose();
  }
  return t;
}

}  // namespace mocap::testing
