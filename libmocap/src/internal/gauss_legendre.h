// The 8-point Gauss–Legendre rule, shared by the arc lengths of paths in R³ (curve/) and on
// S³ (skeleton/) (not installed).
#pragma once

namespace mocap::internal {

// ∫ f over [t0, t1] by the 8-point rule (nodes ±x_i, weights w_i on [-1, 1]; exact for
// polynomials of degree 15).
template <typename F>
double GaussLegendre8(const F& f, double t0, double t1) {
  constexpr double kNode[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                               0.9602898564975363};
  constexpr double kWeight[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                 0.1012285362903763};
  const double half = 0.5 * (t1 - t0), mid = 0.5 * (t0 + t1);
  double sum = 0.0;
  for (int i = 0; i < 4; ++i)
    sum += kWeight[i] * (f(mid - half * kNode[i]) + f(mid + half * kNode[i]));
  return half * sum;
}

}  // namespace mocap::internal
