// The motion graph S(t): distance travelled along the motion path (mm) against time (s), the
// paper's section 3. Stored as a 1D piecewise cubic Bézier whose knots are times (for a
// sampled graph, the frame times, so its samples are the values at the knots). S never
// decreases: every constructor checks it exactly, so an object cannot run backwards.
#pragma once

#include <vector>

#include "mocap/curve/piecewise_bezier.h"
#include "mocap/status.h"

namespace mocap {

// True when the cubic never decreases on [0, 1]. Exact: B' is a quadratic in Bernstein form
// with coefficients d_k = b_{k+1} - b_k, non-negative on [0, 1] iff d0 >= 0, d2 >= 0 and
// d1 >= -sqrt(d0 d2).
bool IsNonDecreasing(const Bezier1& segment);

class MotionGraph {
 public:
  // Remembers the last segment, so that sequential evaluation costs O(1).
  struct Cursor {
    int segment = 0;
  };

  MotionGraph() = default;

  // From a curve over time (knots in s); fails if any segment decreases. A segment that
  // decreases only by rounding (control points off by at most 1e-12 of its values, as
  // splitting a segment that is flat at an end can leave them) is first blended, by the
  // least weight that suffices, with the straight segment between its ends; its ends and
  // every other segment are kept bit for bit.
  static Result<MotionGraph> FromCurve(PiecewiseBezier1 curve);
  // Through samples s_i at the times t_i (strictly increasing, at least two), with a monotone
  // C1 cubic: tangents from the neighbouring slopes, limited (Fritsch–Carlson style, with
  // m_i + m_{i+1} <= 3 times the interval's slope) so that the control points never
  // decrease. Fails if the samples decrease anywhere.
  static Result<MotionGraph> FromSamples(const std::vector<double>& times_s,
                                         const std::vector<double>& distances_mm);
  // As above at the frame times t_i = start_time_s + i / rate_hz.
  static Result<MotionGraph> FromFrameSamples(double start_time_s, double rate_hz,
                                              const std::vector<double>& distances_mm);

  bool empty() const { return curve_.empty(); }
  const PiecewiseBezier1& curve() const { return curve_; }
  double StartTime() const { return curve_.StartKnot(); }
  double EndTime() const { return curve_.EndKnot(); }
  double Duration() const { return EndTime() - StartTime(); }

  // S(t), with t clamped to [StartTime(), EndTime()] (the object rests before and after).
  double Distance(double t) const { return curve_.Evaluate(t); }
  double Distance(double t, Cursor* cursor) const;
  // V(t) = S'(t) in mm/s; zero outside the domain.
  double Velocity(double t) const;
  // S''(t) in mm/s²; zero outside the domain.
  double Acceleration(double t) const;

 private:
  explicit MotionGraph(PiecewiseBezier1 curve) : curve_(std::move(curve)) {}
  PiecewiseBezier1 curve_;
};

}  // namespace mocap
