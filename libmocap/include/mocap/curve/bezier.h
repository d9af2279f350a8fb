// A cubic Bézier segment on the local parameter t in [0, 1], over points of type P: double
// for 1D curves (the motion graph S, displacement functions) and Eigen::Vector3d for 3D
// curves (the motion path Q). Lengths in mm, like every position in the library.
#pragma once

#include <Eigen/Core>
#include <array>
#include <utility>

namespace mocap {

template <typename P>
struct CubicBezier {
  // Control points b0..b3: the segment starts at b0, ends at b3, and leaves b0 towards b1.
  std::array<P, 4> b;

  // B(t) = (1-t)^3 b0 + 3(1-t)^2 t b1 + 3(1-t) t^2 b2 + t^3 b3, evaluated as
  // b0 + sum_k w_k (b_k - b0) so that a segment whose control points are equal (a stop)
  // gives exactly that point: a flat motion graph stays flat to the last bit.
  P Evaluate(double t) const {
    const double s = 1.0 - t;
    const double w1 = 3.0 * s * s * t, w2 = 3.0 * s * t * t, w3 = t * t * t;
    return P(b[0] + w1 * (b[1] - b[0]) + w2 * (b[2] - b[0]) + w3 * (b[3] - b[0]));
  }

  // dB/dt = 3[(1-t)^2 (b1-b0) + 2(1-t)t (b2-b1) + t^2 (b3-b2)].
  P Derivative(double t) const {
    const double s = 1.0 - t;
    return P(3.0 * (s * s * (b[1] - b[0]) + 2.0 * s * t * (b[2] - b[1]) + t * t * (b[3] - b[2])));
  }

  // d2B/dt2 = 6[(1-t)(b2 - 2 b1 + b0) + t (b3 - 2 b2 + b1)].
  P SecondDerivative(double t) const {
    return P(6.0 * ((1.0 - t) * (b[2] - 2.0 * b[1] + b[0]) + t * (b[3] - 2.0 * b[2] + b[1])));
  }

  // de Casteljau subdivision at t: the two halves trace exactly this segment, the first on
  // [0, t], the second on [t, 1], each reparameterised to [0, 1].
  std::pair<CubicBezier, CubicBezier> Split(double t) const {
    const P a01 = Lerp(b[0], b[1], t), a12 = Lerp(b[1], b[2], t), a23 = Lerp(b[2], b[3], t);
    const P a012 = Lerp(a01, a12, t), a123 = Lerp(a12, a23, t);
    const P mid = Lerp(a012, a123, t);
    return {CubicBezier{{b[0], a01, a012, mid}}, CubicBezier{{mid, a123, a23, b[3]}}};
  }

  // The part of this segment on [t0, t1] (0 <= t0 < t1 <= 1), reparameterised to [0, 1].
  CubicBezier Restrict(double t0, double t1) const {
    CubicBezier right = t0 > 0.0 ? Split(t0).second : *this;
    if (t1 >= 1.0) return right;
    return right.Split((t1 - t0) / (1.0 - t0)).first;
  }

  // Control points added one by one: exact, since Bézier curves of one degree are linear in
  // their control points (the paper's section 7, property 1).
  CubicBezier operator+(const CubicBezier& o) const {
    return {{P(b[0] + o.b[0]), P(b[1] + o.b[1]), P(b[2] + o.b[2]), P(b[3] + o.b[3])}};
  }
  CubicBezier operator*(double k) const {
    return {{P(k * b[0]), P(k * b[1]), P(k * b[2]), P(k * b[3])}};
  }

 private:
  static P Lerp(const P& a, const P& c, double t) { return P((1.0 - t) * a + t * c); }
};

using Bezier1 = CubicBezier<double>;
using Bezier3 = CubicBezier<Eigen::Vector3d>;

}  // namespace mocap
