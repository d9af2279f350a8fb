// Seeded random motions for the edit tests, and a helper that turns an error into a test
// failure that shows it.
#pragma once

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "mocap/motion/motion.h"
#include "portable_random.h"

namespace mocap::testing {

// A random C1 path through K points, and S a monotone cubic in time over [0, 10] s from a
// tenth of the path to eight tenths, refined at random knots (so S is smooth across its
// knots, and the C2 checks mean something).
inline Motion RandomMotion(uint64_t seed) {
  std::mt19937_64 rng(seed);
  ::mocap::testing::PortableUniform unit(-1.0, 1.0);
  const int k = 12;
  std::vector<Eigen::Vector3d> p(k + 1), tangent(k + 1);
  for (int i = 0; i <= k; ++i) {
    p[static_cast<size_t>(i)] =
        Eigen::Vector3d(100.0 * i, 60.0 * unit(rng), 900 + 40.0 * unit(rng));
    tangent[static_cast<size_t>(i)] = Eigen::Vector3d(100.0, 50.0 * unit(rng), 30.0 * unit(rng));
  }
  std::vector<Bezier3> segments;
  for (int i = 0; i < k; ++i) {
    const size_t a = static_cast<size_t>(i), b = a + 1;
    segments.push_back(Bezier3{{p[a], p[a] + tangent[a] / 3.0, p[b] - tangent[b] / 3.0, p[b]}});
  }
  MotionPath path{PiecewiseBezier3(segments)};
  const double length = path.Length();
  ::mocap::testing::PortableUniform alpha(0.2, 0.6), beta(0.0, 0.6);
  const double a = alpha(rng), b = beta(rng), c = 1.0 - a - b;
  // s = L (0.1 + 0.7 (a x + b x^2 + c x^3)), x = t / 10: room on the path at both ends.
  const double l = 0.7 * length, s0 = 0.1 * length;
  const Bezier1 cubic{{s0, s0 + l * a / 3.0, s0 + l * (2.0 * a + b) / 3.0, s0 + l * (a + b + c)}};
  std::vector<double> extra;
  ::mocap::testing::PortableUniform when(0.1, 9.9);
  for (int i = 0; i < 20; ++i) extra.push_back(when(rng));
  const PiecewiseBezier1 s = PiecewiseBezier1({0.0, 10.0}, {cubic}).Refined(extra);
  return Motion::Create(std::move(path), MotionGraph::FromCurve(s).value()).value();
}

// The value, or a test failure that shows the error (instead of an exception).
template <typename T>
T Ok(Result<T> r) {
  if (!r.ok()) {
    ADD_FAILURE() << r.status().ToString();
    return T();
  }
  return std::move(r).value();
}

}  // namespace mocap::testing
