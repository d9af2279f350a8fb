#include "mocap/curve/arc_length.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "internal/gauss_legendre.h"

namespace mocap {
namespace {

// Interior points where a piece's table polynomial is checked against the quadrature.
constexpr double kCheckSigma[5] = {0.1, 0.3, 0.5, 0.7, 0.9};

constexpr int kMaxNewtonSteps = 100;

}  // namespace

Status ArcLengthOptions::Validate() const {
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0))
    return {ErrorCode::kInvalidArgument, "relative_tolerance must lie in (0, 1)"};
  if (!(fast_inverse_tolerance_mm > 0.0))
    return {ErrorCode::kInvalidArgument, "fast_inverse_tolerance_mm must be positive"};
  if (max_depth < 1 || max_depth > 60)
    return {ErrorCode::kInvalidArgument, "max_depth must lie in [1, 60]"};
  return Status::Ok();
}

ArcLength::ArcLength(const PiecewiseBezier3& curve, const ArcLengthOptions& options)
    : curve_(curve), options_(options) {
  const Status valid = options.Validate();
  MOCAP_CHECK(valid.ok(), valid.message().c_str());
  MOCAP_CHECK(!curve.empty(), "arc length of an empty curve");
  const int n = curve.SegmentCount();
  derivatives_.resize(static_cast<size_t>(n));
  segment_first_piece_.reserve(static_cast<size_t>(n) + 1);
  pieces_.reserve(static_cast<size_t>(n) * 4);
  piece_start_s_.reserve(static_cast<size_t>(n) * 4 + 1);
  piece_start_s_.push_back(0.0);
  for (int i = 0; i < n; ++i) AddSegment(i);
  segment_first_piece_.push_back(pieces_.size());
}

void ArcLength::AddSegment(int i) {
  const Bezier3& seg = curve_.segment(i);
  const Eigen::Vector3d d0 = seg.b[1] - seg.b[0], d1 = seg.b[2] - seg.b[1],
                        d2 = seg.b[3] - seg.b[2];
  derivatives_[static_cast<size_t>(i)] = {3.0 * d0, 6.0 * (d1 - d0), 3.0 * (d0 - 2.0 * d1 + d2)};
  segment_first_piece_.push_back(pieces_.size());
  const double polygon = d0.norm() + d1.norm() + d2.norm();
  if (polygon == 0.0) {
    EmitPiece(i, 0.0, 1.0, 0.0, options_.max_depth);  // a single point
  } else {
    BuildSegment(i, 0.0, 1.0, 0, options_.relative_tolerance * polygon);
  }
}

ArcLength::ArcLength(const PiecewiseBezier3& curve, const ArcLength& previous)
    : curve_(curve), options_(previous.options_) {
  MOCAP_CHECK(!curve.empty(), "arc length of an empty curve");
  const int n = curve.SegmentCount(), old_n = previous.curve_.SegmentCount();
  auto same = [&](int i, int j) { return curve.segment(i).b == previous.curve_.segment(j).b; };
  int prefix = 0;
  while (prefix < std::min(n, old_n) && same(prefix, prefix)) ++prefix;
  int suffix = 0;
  while (suffix < std::min(n, old_n) - prefix && same(n - 1 - suffix, old_n - 1 - suffix)) ++suffix;
  derivatives_.resize(static_cast<size_t>(n));
  // The shared start: copied as it is.
  const size_t prefix_pieces = previous.segment_first_piece_[static_cast<size_t>(prefix)];
  // Room for everything up front: growing while the changed stretch is built would copy the
  // shared start again.
  const size_t changed_segments = static_cast<size_t>(std::max(0, n - suffix - prefix));
  const size_t expected = previous.pieces_.size() + 64 * changed_segments;
  pieces_.reserve(expected);
  piece_start_s_.reserve(expected + 1);
  segment_first_piece_.reserve(static_cast<size_t>(n) + 1);
  std::copy(previous.derivatives_.begin(), previous.derivatives_.begin() + prefix,
            derivatives_.begin());
  pieces_.assign(previous.pieces_.begin(),
                 previous.pieces_.begin() + static_cast<long>(prefix_pieces));
  piece_start_s_.assign(previous.piece_start_s_.begin(),
                        previous.piece_start_s_.begin() + static_cast<long>(prefix_pieces) + 1);
  segment_first_piece_.assign(previous.segment_first_piece_.begin(),
                              previous.segment_first_piece_.begin() + prefix);
  // The changed stretch: built.
  for (int i = prefix; i < n - suffix; ++i) AddSegment(i);
  // The shared end: copied in bulk, then renumbered and moved along by the change of
  // length before it.
  const int old_first = old_n - suffix;
  const size_t old_piece = previous.segment_first_piece_[static_cast<size_t>(old_first)];
  const double shift = piece_start_s_.back() - previous.piece_start_s_[old_piece];
  const int renumber = n - old_n;
  const size_t new_piece = pieces_.size();
  std::copy(previous.derivatives_.begin() + old_first, previous.derivatives_.end(),
            derivatives_.begin() + (old_first + renumber));
  pieces_.insert(pieces_.end(), previous.pieces_.begin() + static_cast<long>(old_piece),
                 previous.pieces_.end());
  for (size_t p = new_piece; p < pieces_.size(); ++p) pieces_[p].segment += renumber;
  const size_t first_s = piece_start_s_.size();
  piece_start_s_.insert(piece_start_s_.end(),
                        previous.piece_start_s_.begin() + static_cast<long>(old_piece) + 1,
                        previous.piece_start_s_.end());
  for (size_t p = first_s; p < piece_start_s_.size(); ++p) piece_start_s_[p] += shift;
  const long moved = static_cast<long>(new_piece) - static_cast<long>(old_piece);
  for (int j = old_first; j < old_n; ++j) {
    segment_first_piece_.push_back(static_cast<size_t>(
        static_cast<long>(previous.segment_first_piece_[static_cast<size_t>(j)]) + moved));
  }
  segment_first_piece_.push_back(pieces_.size());
}

double ArcLength::SegmentSpeed(int segment, double t) const {
  const Derivative& d = derivatives_[static_cast<size_t>(segment)];
  return (d.a + t * (d.b + t * d.c)).norm();
}

Eigen::Vector3d ArcLength::SegmentDerivative(int segment, double t) const {
  const Derivative& d = derivatives_[static_cast<size_t>(segment)];
  return d.a + t * (d.b + t * d.c);
}

Eigen::Vector3d ArcLength::SegmentSecondDerivative(int segment, double t) const {
  const Derivative& d = derivatives_[static_cast<size_t>(segment)];
  return d.b + 2.0 * t * d.c;
}

double ArcLength::Integrate(int segment, double t0, double t1) const {
  return internal::GaussLegendre8([&](double t) { return SegmentSpeed(segment, t); }, t0, t1);
}

void ArcLength::BuildSegment(int segment, double t0, double t1, int depth, double tolerance) {
  const double tm = 0.5 * (t0 + t1);
  const double whole = Integrate(segment, t0, t1);
  const double left = Integrate(segment, t0, tm), right = Integrate(segment, tm, t1);
  if (depth < options_.max_depth && std::abs(left + right - whole) > tolerance * (t1 - t0)) {
    BuildSegment(segment, t0, tm, depth + 1, tolerance);
    BuildSegment(segment, tm, t1, depth + 1, tolerance);
    return;
  }
  EmitPiece(segment, t0, tm, left, depth + 1);
  EmitPiece(segment, tm, t1, right, depth + 1);
}

void ArcLength::EmitPiece(int segment, double t0, double t1, double length, int depth) {
  Piece piece{};
  piece.t0 = t0;
  piece.t1 = t1;
  piece.segment = segment;
  const double s0 = piece_start_s_.back();
  if (length > 0.0) {
    const Eigen::Vector3d d0 = SegmentDerivative(segment, t0), d1 = SegmentDerivative(segment, t1);
    const double v0 = d0.norm(), v1 = d1.norm();
    // Quintic Hermite data for t(sigma), sigma = (s - s0) / length: t, dt/dsigma = length / v
    // and d2t/dsigma2 = -length^2 (Q'.Q'') / v^4 at both ends.
    bool certified = false;
    // No table can be closer than the quadrature's own rounding: on a piece 1e12 mm long
    // (a wild sample) 1e-7 mm is below double precision and would halve the piece down to
    // max_depth, 2^40 pieces. Segments of ordinary takes (control polygons under 1e5 mm)
    // keep the option's tolerance exactly.
    const std::array<Eigen::Vector3d, 4>& b = curve_.segment(segment).b;
    const double polygon = (b[1] - b[0]).norm() + (b[2] - b[1]).norm() + (b[3] - b[2]).norm();
    const double tolerance = std::max(options_.fast_inverse_tolerance_mm, 1e-12 * polygon);
    if (v0 > 0.0 && v1 > 0.0) {
      const double m0 = length / v0, m1 = length / v1;
      const double a0 =
          -length * length * d0.dot(SegmentSecondDerivative(segment, t0)) / (v0 * v0 * v0 * v0);
      const double a1 =
          -length * length * d1.dot(SegmentSecondDerivative(segment, t1)) / (v1 * v1 * v1 * v1);
      const double dt = t1 - t0;
      piece.c[0] = t0;
      piece.c[1] = m0;
      piece.c[2] = 0.5 * a0;
      piece.c[3] = 10.0 * dt - 6.0 * m0 - 4.0 * m1 - 0.5 * (3.0 * a0 - a1);
      piece.c[4] = -15.0 * dt + 8.0 * m0 + 7.0 * m1 + 0.5 * (3.0 * a0 - 2.0 * a1);
      piece.c[5] = 6.0 * dt - 3.0 * m0 - 3.0 * m1 - 0.5 * (a0 - a1);
      certified = std::isfinite(piece.c[3] + piece.c[4] + piece.c[5]);
      for (double sigma : kCheckSigma) {
        if (!certified) break;
        const double t = piece.Table(sigma);
        certified =
            t >= t0 && t <= t1 && std::abs(Integrate(segment, t0, t) - sigma * length) <= tolerance;
      }
    }
    if (!certified && depth < options_.max_depth) {
      const double tm = 0.5 * (t0 + t1);
      EmitPiece(segment, t0, tm, Integrate(segment, t0, tm), depth + 1);
      EmitPiece(segment, tm, t1, Integrate(segment, tm, t1), depth + 1);
      return;
    }
    piece.newton = !certified;
    piece.inv_ds = 1.0 / length;
  } else {
    piece.c[0] = t1;  // zero length: the last parameter of the stretch
  }
  pieces_.push_back(piece);
  piece_start_s_.push_back(s0 + length);
}

size_t ArcLength::NewtonPieceCount() const {
  return static_cast<size_t>(
      std::count_if(pieces_.begin(), pieces_.end(), [](const Piece& p) { return p.newton; }));
}

double ArcLength::Speed(CurveParameter p) const { return SegmentSpeed(p.segment, p.t); }

double ArcLength::ToCurveParameter(CurveParameter p) const {
  const std::vector<double>& k = curve_.knots();
  const size_t i = static_cast<size_t>(p.segment);
  return k[i] + p.t * (k[i + 1] - k[i]);
}

double ArcLength::Length(CurveParameter p) const {
  const size_t first = segment_first_piece_[static_cast<size_t>(p.segment)];
  const size_t last = segment_first_piece_[static_cast<size_t>(p.segment) + 1];
  const double t = std::clamp(p.t, 0.0, 1.0);
  // The last piece of the segment whose t0 <= t.
  size_t lo = first, hi = last;  // invariant: pieces_[lo].t0 <= t, answer in [lo, hi)
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    if (pieces_[mid].t0 <= t)
      lo = mid;
    else
      hi = mid;
  }
  const Piece& piece = pieces_[lo];
  if (piece.inv_ds == 0.0) return piece_start_s_[lo];
  return piece_start_s_[lo] + Integrate(p.segment, piece.t0, t);
}

double ArcLength::Length(double u) const {
  const int i = curve_.Locate(u);
  return Length(CurveParameter{i, std::clamp(curve_.LocalParameter(i, u), 0.0, 1.0)});
}

size_t ArcLength::LocatePiece(double s, Cursor* cursor) const {
  // The last piece whose start is <= s (so zero-length pieces are passed over).
  const size_t n = pieces_.size();
  if (cursor != nullptr) {
    size_t j = std::min(cursor->piece, n - 1);
    if (piece_start_s_[j] <= s) {
      // Walk forward a few pieces (sequential access), else fall back to binary search.
      for (int step = 0; step < 8; ++step) {
        if (j + 1 >= n || piece_start_s_[j + 1] > s) {
          cursor->piece = j;
          return j;
        }
        ++j;
      }
    }
  }
  const auto begin = piece_start_s_.begin();
  size_t j = static_cast<size_t>(std::upper_bound(begin, begin + static_cast<long>(n), s) - begin);
  j = j == 0 ? 0 : j - 1;
  if (cursor != nullptr) cursor->piece = j;
  return j;
}

double ArcLength::SolveInPiece(size_t j, double s, double t) const {
  const Piece& piece = pieces_[j];
  const double target = s - piece_start_s_[j];  // length to cover from piece.t0
  double lo = piece.t0, hi = piece.t1;
  const double tolerance = 1e-13 * std::max(TotalLength(), 1e-300);
  t = std::clamp(t, lo, hi);
  for (int step = 0; step < kMaxNewtonSteps; ++step) {
    const double f = Integrate(piece.segment, piece.t0, t) - target;
    if (std::abs(f) <= tolerance) break;
    if (f < 0.0)
      lo = t;
    else
      hi = t;
    if (hi - lo <= 4.0 * std::numeric_limits<double>::epsilon()) break;
    const double speed = SegmentSpeed(piece.segment, t);
    const double next = speed > 0.0 ? t - f / speed : lo - 1.0;
    // Keep Newton while it stays strictly inside the bracket; otherwise bisect.
    t = (next > lo && next < hi) ? next : 0.5 * (lo + hi);
  }
  return t;
}

CurveParameter ArcLength::Invert(double s, Cursor* cursor, bool exact) const {
  if (!(s < TotalLength())) return {curve_.SegmentCount() - 1, 1.0};
  if (!(s > 0.0)) s = 0.0;
  const size_t j = LocatePiece(s, cursor);
  const Piece& piece = pieces_[j];
  if (piece.inv_ds == 0.0) return {piece.segment, piece.c[0]};
  const double sigma = (s - piece_start_s_[j]) * piece.inv_ds;
  if (piece.newton)
    return {piece.segment, SolveInPiece(j, s, piece.t0 + sigma * (piece.t1 - piece.t0))};
  const double table = std::clamp(piece.Table(sigma), piece.t0, piece.t1);
  return {piece.segment, exact ? SolveInPiece(j, s, table) : table};
}

CurveParameter ArcLength::Inverse(double s, Cursor* cursor) const {
  return Invert(s, cursor, true);
}

CurveParameter ArcLength::InverseFast(double s, Cursor* cursor) const {
  return Invert(s, cursor, false);
}

}  // namespace mocap
