// The rotation path: a joint's orientations as a path on the unit quaternions S³ (the
// paper's section 9: "the rotation of the object could be represented as a path along the
// surface of a sphere ... and tick-marks adjusted along this path"), the counterpart of the
// marker's MotionPath Q, with its own arc length A(u) and A⁻¹. Angles in degrees.
//
// The curve is a piecewise cubic Bézier in R⁴ (quaternion coefficients w, x, y, z), projected
// onto the sphere: q(u) = B(u) / |B(u)|. Each segment is a spherical cubic: it lies on S³
// exactly, it interpolates its end keys (which are unit quaternions), leaves them along
// b1 - b0 and b3 - b2 (projected onto the tangent space), and is as smooth as B where B does
// not vanish. It keeps away from the origin by construction: every segment must have a
// direction d with d·b_k > 0 for its four control points (checked at Create, with d the
// normalised sum of the control points), so B(u)·d > 0 on the whole segment (convex hull),
// and the whole segment lies in one open hemisphere: no sign flip can happen inside it.
// Consecutive segments must meet at the same unit quaternion (not its negative): the path is
// sign-continuous, so q and -q, which are the same rotation, never alternate along it.
//
// Arc length is the rotation angle travelled in SO(3), twice the geodesic length on S³:
// A(u) = (360 / pi) ∫ |q'(u)| du degrees, with |q'| = sqrt(|B'|² - (q·B')²) / |B|. It is
// tabulated as ArcLength does for R³ (curve/arc_length.h): each segment split into pieces
// by halving until the 8-point Gauss–Legendre estimate of a piece agrees with the sum of its
// halves to `relative_tolerance` of the segment's angle (times the piece's share of the
// segment); A inside a piece is the piece's start plus one quadrature, and A⁻¹ is safeguarded
// Newton on that same quadrature inside the bracketing piece, so A(A⁻¹(s)) = s to about
// 1e-13 of the path's angle. The sum of the pieces' accepted discrepancies is kept as a
// certificate of A's own accuracy (QuadratureErrorBoundDeg).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "mocap/curve/arc_length.h"
#include "mocap/curve/piecewise_bezier.h"
#include "mocap/status.h"

namespace mocap {

// Quaternion coefficients in the order (w, x, y, z), w the scalar part.
using Bezier4 = CubicBezier<Eigen::Vector4d>;
using PiecewiseBezier4 = PiecewiseBezier<Eigen::Vector4d>;

// (w, x, y, z) to Eigen's quaternion and back.
inline Eigen::Quaterniond ToQuaternion(const Eigen::Vector4d& wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}
inline Eigen::Vector4d ToWxyz(const Eigen::Quaterniond& q) {
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}
// The angle (degrees, in [0, 180]) of the rotation taking a to b: 2 acos |a·b| for unit
// quaternions, computed as 4 atan2(|a - ±b|, |a + ±b|) so that it is accurate near 0.
double RotationAngleDeg(const Eigen::Vector4d& a, const Eigen::Vector4d& b);

struct RotationPathOptions {
  // A piece is accepted when its 8-point Gauss–Legendre angle and the sum of its halves'
  // differ by at most this fraction of the segment's angle, times the piece's share of the
  // segment's parameter interval (in (0, 1)).
  double relative_tolerance = 1e-12;
  // A segment's parameter interval is halved at most this many times (in [1, 60]).
  int max_depth = 40;

  // Ok, or kInvalidArgument naming the first field out of its range.
  Status Validate() const;
};

class RotationPath {
 public:
  RotationPath() = default;
  // Fails (kInvalidArgument, naming the segment) when a control point is not finite, when a
  // segment's control points do not lie in one open hemisphere (see above), when an end key
  // is not a unit quaternion (to 1e-9), or when consecutive segments do not meet at the
  // same unit quaternion (to 1e-9; a sign flip between them is named as such).
  static Result<RotationPath> Create(PiecewiseBezier4 curve,
                                     const RotationPathOptions& options = {});

  const PiecewiseBezier4& curve() const { return curve_; }
  bool empty() const { return curve_.empty(); }
  // L: the rotation angle travelled along the whole path (degrees).
  double LengthDeg() const { return piece_start_deg_.empty() ? 0.0 : piece_start_deg_.back(); }
  // A(u) for the curve's own parameter u (its knots), clamped to the domain; A at a point.
  double AngleDeg(double u) const;
  double AngleDeg(CurveParameter p) const;
  // A⁻¹(s), s clamped to [0, L]: safeguarded Newton in the piece that brackets s (at most
  // 100 steps), to |A(u) - s| of about 1e-13 L. Where A is flat (the path rests), the last
  // parameter of the flat stretch.
  CurveParameter Inverse(double angle_deg) const;
  double ToCurveParameter(CurveParameter p) const;
  CurveParameter ToSegmentParameter(double u) const;

  // The unit quaternion (w, x, y, z) at p, and as a rotation.
  Eigen::Vector4d UnitQuaternion(CurveParameter p) const;
  Eigen::Quaterniond Orientation(CurveParameter p) const { return ToQuaternion(UnitQuaternion(p)); }
  Eigen::Quaterniond Orientation(double u) const { return Orientation(ToSegmentParameter(u)); }
  // q(A⁻¹(s)): the orientation after turning s degrees along the path.
  Eigen::Quaterniond OrientationAtAngle(double angle_deg) const {
    return Orientation(Inverse(angle_deg));
  }
  // dA/dt at p with respect to the segment's local parameter (degrees per unit t).
  double SpeedDeg(CurveParameter p) const;
  // The world-frame axis the orientation turns about at p (unit; zero where the path rests):
  // the direction of the vector part of q' q*, so that the angular velocity is this axis
  // times the angular speed.
  Eigen::Vector3d TurnAxis(CurveParameter p) const;

  // Σ over pieces of |8-point estimate - sum of halves| (degrees): a bound on A's
  // quadrature error (pessimistic: the halves' sum is far more accurate than the difference).
  double QuadratureErrorBoundDeg() const { return quadrature_error_deg_; }
  size_t PieceCount() const { return pieces_.size(); }

 private:
  struct Piece {
    int segment;
    double t0, t1;
  };
  double Speed(int segment, double t) const;
  double Integrate(int segment, double t0, double t1) const;
  void Build(int segment, double t0, double t1, int depth, double tolerance);

  PiecewiseBezier4 curve_;
  RotationPathOptions options_;
  std::vector<Piece> pieces_;
  std::vector<double> piece_start_deg_;      // pieces_.size() + 1 entries; the last is L
  std::vector<size_t> segment_first_piece_;  // SegmentCount() + 1 entries
  double quadrature_error_deg_ = 0.0;
};

}  // namespace mocap
