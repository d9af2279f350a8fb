// The motion path Q(u): the 3D spline along which a marker travels (the paper's section 3),
// with its arc-length function A(u) built once. Lengths in mm.
#pragma once

#include <Eigen/Core>

#include "mocap/curve/arc_length.h"
#include "mocap/curve/piecewise_bezier.h"

namespace mocap {

class MotionPath {
 public:
  MotionPath() = default;
  explicit MotionPath(const PiecewiseBezier3& q, const ArcLengthOptions& options = {})
      : arc_length_(q, options) {}
  // A changed version of `previous`: the arc-length tables of the segments it shares with
  // it at both ends are reused (see ArcLength).
  MotionPath(const PiecewiseBezier3& q, const MotionPath& previous)
      : arc_length_(q, previous.arc_length_) {}

  const PiecewiseBezier3& curve() const { return arc_length_.curve(); }
  const ArcLength& arc_length() const { return arc_length_; }
  bool empty() const { return curve().empty(); }
  // L, the length of the whole path.
  double Length() const { return arc_length_.TotalLength(); }

  // Q(u) for the curve's own parameter u, clamped to its domain.
  Eigen::Vector3d Position(double u) const { return curve().Evaluate(u); }
  Eigen::Vector3d Position(CurveParameter p) const {
    return curve().segment(p.segment).Evaluate(p.t);
  }
  // Q(A⁻¹(s)): the point at distance s along the path (s clamped to [0, L]).
  Eigen::Vector3d PointAtDistance(double s) const { return Position(arc_length_.Inverse(s)); }
  // The unit tangent dQ/ds at p. Where Q' vanishes (a cusp, or a path that stands still),
  // the direction of Q'' (the one-sided limit of the tangent), or zero if that vanishes too.
  Eigen::Vector3d UnitTangent(CurveParameter p) const;

 private:
  ArcLength arc_length_;
};

}  // namespace mocap
