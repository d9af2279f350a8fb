// The smoothest piecewise cubic meeting given conditions (least integral of F''^2, an
// equality-constrained quadratic program solved through its KKT system): the construction
// behind every displacement function, and behind the spatial translation's falloff in u.
#pragma once

#include <vector>

#include "mocap/curve/piecewise_bezier.h"
#include "mocap/status.h"

namespace mocap::internal {

// F^(order) at knot index `knot` equals `value` (order 0, 1 or 2).
struct Condition {
  int knot;
  int order;
  double value;
};

// The piecewise cubic on `knots` (strictly increasing), C^c at the interior knots (c = 1 or
// 2), meeting the conditions (values exactly, derivatives to rounding) with the least
// integral of F''^2. Fails if the conditions contradict each other.
Result<PiecewiseBezier1> Smoothest(const std::vector<double>& knots, int c,
                                   const std::vector<Condition>& conditions);

}  // namespace mocap::internal
