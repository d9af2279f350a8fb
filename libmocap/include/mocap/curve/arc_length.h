// The arc-length function A(u) of a 3D piecewise Bézier curve and its inverse A⁻¹(s)
// (the paper's section 3: P(t) = Q(A⁻¹(S(t)))). Lengths in mm.
//
// Construction splits every segment into pieces, halving the parameter interval until
// 8-point Gauss–Legendre quadrature of the speed |Q'| agrees with the sum over the two halves
// (adaptive where a segment is long or curved, and around cusps where Q' vanishes). Within a
// piece, A(u) is the piece's start length plus one quadrature. Each piece also carries a
// quintic for u as a function of s (Hermite data at its ends: u, du/ds = 1/|Q'| and
// d2u/ds2 = -(Q'.Q'')/|Q'|^4), accepted only when its arc-length error, checked against the
// quadrature at five interior points, is below `fast_inverse_tolerance_mm`; otherwise the
// piece is halved again, and a piece that still fails at the depth limit (next to a cusp)
// is solved by Newton instead.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mocap/curve/piecewise_bezier.h"

namespace mocap {

struct ArcLengthOptions {
  // A piece is accepted for quadrature when its 8-point estimate and the sum of its halves'
  // estimates differ by at most this fraction of the segment's control-polygon length, times
  // the piece's share of the segment's parameter interval; so A(u) is accurate to about this
  // relative error (the estimate is pessimistic).
  double relative_tolerance = 1e-12;
  // The largest arc-length error (mm) allowed for the table inverse InverseFast(); since
  // |dQ/ds| = 1, it is also the largest position error along the curve.
  double fast_inverse_tolerance_mm = 1e-7;
  // A segment's parameter interval is halved at most this many times (pieces no narrower
  // than 2^-max_depth of a segment).
  int max_depth = 40;

  Status Validate() const;
};

// A point on a piecewise curve: its segment and the local parameter t in [0, 1] there.
struct CurveParameter {
  int segment = 0;
  double t = 0.0;
};

class ArcLength {
 public:
  // Remembers where the last lookup ended, so that sequential lookups (increasing s, as when
  // resampling frame by frame) cost O(1) instead of a binary search. One per thread.
  struct Cursor {
    size_t piece = 0;
  };

  ArcLength() = default;
  explicit ArcLength(const PiecewiseBezier3& curve, const ArcLengthOptions& options = {});
  // The same, reusing the tables of `previous` (built with the same options) for the
  // segments that `curve` shares with it at its start and at its end (equal control
  // points): an edit that changes a stretch of a long path rebuilds that stretch only.
  ArcLength(const PiecewiseBezier3& curve, const ArcLength& previous);

  // L = A(end of the curve).
  double TotalLength() const { return piece_start_s_.empty() ? 0.0 : piece_start_s_.back(); }
  // A(u) for the curve's own parameter u (its knot domain), clamped to that domain.
  double Length(double u) const;
  // A at a segment and local parameter.
  double Length(CurveParameter p) const;

  // A⁻¹(s) with s clamped to [0, L], solved by safeguarded Newton inside the piece that
  // brackets s (Newton steps that leave the bracket or stall become bisections; at most 100
  // steps), to an arc-length error of about 1e-13 L. Where A is flat (a zero-length stretch),
  // the last parameter of the stretch.
  CurveParameter Inverse(double s, Cursor* cursor = nullptr) const;
  // A⁻¹(s) from the table: arc-length error at most `fast_inverse_tolerance_mm`, about ten
  // times cheaper than Inverse(); falls back to Inverse() on the pieces next to cusps.
  CurveParameter InverseFast(double s, Cursor* cursor = nullptr) const;

  // The curve's own parameter u for a (segment, t) pair.
  double ToCurveParameter(CurveParameter p) const;
  // Speed |dQ/dt| with respect to the local parameter of segment p.segment.
  double Speed(CurveParameter p) const;

  size_t PieceCount() const { return pieces_.size(); }
  // Pieces solved by Newton because their table polynomial could not be certified.
  size_t NewtonPieceCount() const;
  const PiecewiseBezier3& curve() const { return curve_; }
  const ArcLengthOptions& options() const { return options_; }

 private:
  struct Piece {
    double inv_ds;  // 1 / (s1 - s0), or 0 for a zero-length piece
    double c[6];    // t(sigma) = c0 + c1 sigma + ... + c5 sigma^5, sigma = (s - s0) inv_ds
    double t0, t1;  // the piece's local parameter interval within its segment
    int32_t segment;
    bool newton;  // the polynomial is not certified: solve by Newton

    double Table(double sigma) const {
      return c[0] +
             sigma * (c[1] + sigma * (c[2] + sigma * (c[3] + sigma * (c[4] + sigma * c[5]))));
    }
  };
  // Power-basis coefficients of a segment's derivative: Q'(t) = a + t (b + t c).
  struct Derivative {
    Eigen::Vector3d a, b, c;
  };

  double SegmentSpeed(int segment, double t) const;
  // Q'(t) and Q''(t) of a segment.
  Eigen::Vector3d SegmentDerivative(int segment, double t) const;
  Eigen::Vector3d SegmentSecondDerivative(int segment, double t) const;
  double Integrate(int segment, double t0, double t1) const;
  void BuildSegment(int segment, double t0, double t1, int depth, double tolerance);
  void EmitPiece(int segment, double t0, double t1, double length, int depth);
  // Derivative and pieces of segment i, built afresh (after those of segment i - 1).
  void AddSegment(int i);
  size_t LocatePiece(double s, Cursor* cursor) const;
  // A⁻¹(s): the table's value, refined by Newton when `exact`.
  CurveParameter Invert(double s, Cursor* cursor, bool exact) const;
  double SolveInPiece(size_t piece, double s, double t_guess) const;

  PiecewiseBezier3 curve_;
  ArcLengthOptions options_;
  std::vector<Derivative> derivatives_;
  std::vector<Piece> pieces_;
  std::vector<double> piece_start_s_;        // pieces_.size() + 1 entries; the last is L
  std::vector<size_t> segment_first_piece_;  // SegmentCount() + 1 entries
};

}  // namespace mocap
