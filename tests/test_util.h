// Helpers shared by the tests: a seeded generator with fully specified output (no std::
// distributions, whose output differs between standard libraries) and random curves.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "mocap/curve/piecewise_bezier.h"

namespace mocap::testing {

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  Eigen::Vector3d Point(double half_width) {
    return {Uniform(-half_width, half_width), Uniform(-half_width, half_width),
            Uniform(-half_width, half_width)};
  }

 private:
  std::mt19937_64 engine_;
};

// A C0 curve of `segments` random segments (joined end to start) within a box of `size` mm.
inline PiecewiseBezier3 RandomCurve(Rng& rng, int segments, double size = 500.0) {
  std::vector<Bezier3> s(static_cast<size_t>(segments));
  Eigen::Vector3d start = rng.Point(size);
  for (auto& seg : s) {
    seg.b[0] = start;
    seg.b[1] = start + rng.Point(size / 4);
    seg.b[3] = start + rng.Point(size / 2);
    seg.b[2] = seg.b[3] + rng.Point(size / 4);
    start = seg.b[3];
  }
  return PiecewiseBezier3(std::move(s));
}

}  // namespace mocap::testing
