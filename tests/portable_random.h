// Seeded random numbers that every standard library gives alike. std::mt19937_64's output is
// fixed by the standard; its distributions are not (libstdc++ and libc++ draw different
// normals from the same engine), so the tests draw through these instead: a uniform from
// the top 53 bits of one engine output, a normal by Marsaglia's polar method.
#pragma once

#include <cmath>
#include <random>

namespace mocap::testing {

// Uniform on [lo, hi).
class PortableUniform {
 public:
  PortableUniform(double lo = 0.0, double hi = 1.0) : lo_(lo), hi_(hi) {}
  double operator()(std::mt19937_64& rng) const {
    return lo_ + (hi_ - lo_) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
  }

 private:
  double lo_, hi_;
};

// Normal with the given mean and standard deviation. Each accepted pair gives two values.
class PortableNormal {
 public:
  PortableNormal(double mean = 0.0, double sigma = 1.0) : mean_(mean), sigma_(sigma) {}
  double operator()(std::mt19937_64& rng) {
    if (has_spare_) {
      has_spare_ = false;
      return mean_ + sigma_ * spare_;
    }
    const PortableUniform unit(-1.0, 1.0);
    double u = 0.0, v = 0.0, s = 0.0;
    do {
      u = unit(rng);
      v = unit(rng);
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return mean_ + sigma_ * u * f;
  }

 private:
  double mean_, sigma_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace mocap::testing
