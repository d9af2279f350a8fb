// Displacement functions on [0, 1] (the paper's section 4): 1D piecewise cubic Béziers that,
// added to a curve over a time range, meet a goal at one time and blend it into the range
// with the chosen continuity. Each is built as the smoothest piecewise cubic (least
// integral of F''^2) that meets its conditions exactly, so the shape parameters below act
// as conditions and the rest follows; the conditions hold to rounding.
#pragma once

#include "mocap/curve/piecewise_bezier.h"
#include "mocap/status.h"

namespace mocap {

// C1: value and slope are zero at the range ends and continuous inside. C2: the second
// derivative as well.
enum class Continuity { kC1, kC2 };

// Shape of the positional displacement function (the paper's figure 3), each in [0, 1].
struct DisplacementShape {
  // Width of the peak: F stays at 1 over this fraction of the half-range on each side of
  // the edited time (0: a single peak).
  double k = 0.0;
  // Blending at the start and at the end: F's value half-way between the range end and the
  // peak. 0.5 gives the symmetric smoothstep; smaller values blend later and faster,
  // larger ones earlier. Values that make F leave [0, 1] are refused.
  double b1 = 0.5;
  double b2 = 0.5;
};

// F(0) = F(1) = 0, F'(0) = F'(1) = 0, F(x) = 1, F'(x) = 0 (and F'' = 0 at those places for
// C2), for the edited time at x in (0, 1). Temporal and spatial translation (4.1, 4.2).
Result<PiecewiseBezier1> PositionalDisplacement(double x, const DisplacementShape& shape = {},
                                                Continuity continuity = Continuity::kC1);

// G(0) = G(1) = 0, G'(0) = G'(1) = 0, G(x) = 0, G'(x) = 1 (second derivatives zero at the
// ends for C2): added to S as dv * (t_beta - t_alpha) * G, it changes the speed at x by dv
// and keeps the position there and the duration (velocity control, 4.4).
Result<PiecewiseBezier1> VelocityDisplacement(double x, Continuity continuity = Continuity::kC1);

// The correction a scale operation needs (4.3.2, 4.3.3): F(0) = F(1) = 0 with the given
// slopes d0, d1 at the ends (and second derivatives e0, e1 for C2), zero on [k, 1 - k]: its
// range of influence is the fraction k of the range at each end, k in (0, 0.5].
Result<PiecewiseBezier1> EndCorrection(double d0, double d1, double e0, double e1, double k,
                                       Continuity continuity = Continuity::kC1);

}  // namespace mocap
