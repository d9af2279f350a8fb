#include "mocap/skeleton/rotation_path.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "internal/gauss_legendre.h"

namespace mocap {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Degrees of SO(3) rotation per radian travelled on S³: 2 · 180 / pi.
constexpr double kDegPerSphereRadian = 360.0 / kPi;
constexpr int kMaxNewtonSteps = 100;

std::string Text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

}  // namespace

double RotationAngleDeg(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  const Eigen::Vector4d c = a.dot(b) < 0.0 ? Eigen::Vector4d(-b) : b;
  return 4.0 * std::atan2((a - c).norm(), (a + c).norm()) * 180.0 / kPi;
}

Status RotationPathOptions::Validate() const {
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0))
    return {ErrorCode::kInvalidArgument,
            "relative_tolerance must lie in (0, 1), got " + Text(relative_tolerance)};
  if (max_depth < 1 || max_depth > 60)
    return {ErrorCode::kInvalidArgument,
            "max_depth must lie in [1, 60], got " + std::to_string(max_depth)};
  return Status::Ok();
}

Result<RotationPath> RotationPath::Create(PiecewiseBezier4 curve,
                                          const RotationPathOptions& options) {
  if (Status s = options.Validate(); !s.ok()) return s;
  if (curve.empty()) return Status(ErrorCode::kInvalidArgument, "a rotation path needs a segment");
  for (int i = 0; i < curve.SegmentCount(); ++i) {
    const Bezier4& seg = curve.segment(i);
    const std::string where = "rotation path segment " + std::to_string(i);
    Eigen::Vector4d sum = Eigen::Vector4d::Zero();
    for (const Eigen::Vector4d& b : seg.b) {
      if (!b.allFinite())
        return Status(ErrorCode::kInvalidArgument, where + ": a control point is not finite");
      sum += b;
    }
    for (int end : {0, 3}) {
      const double n = seg.b[static_cast<size_t>(end)].norm();
      if (std::abs(n - 1.0) > 1e-9)
        return Status(ErrorCode::kInvalidArgument, where + ": end key b" + std::to_string(end) +
                                                       " is not a unit quaternion (norm " +
                                                       Text(n) + ")");
    }
    const double sum_norm = sum.norm();
    for (size_t k = 0; k < 4; ++k) {
      if (!(sum_norm > 0.0 && seg.b[k].dot(sum) / sum_norm > 0.0))
        return Status(ErrorCode::kInvalidArgument,
                      where + ": control points do not lie in one open hemisphere (b" +
                          std::to_string(k) +
                          " faces away from their sum), so B(u) could pass "
                          "through zero and the quaternion flip sign inside the segment");
    }
    if (i > 0) {
      const Eigen::Vector4d& end = curve.segment(i - 1).b[3];
      if ((end - seg.b[0]).norm() > 1e-9) {
        const bool flip = (end + seg.b[0]).norm() <= 1e-9;
        return Status(ErrorCode::kInvalidArgument,
                      where + (flip ? " starts at the negative of the previous segment's end "
                                      "(a sign flip: the same rotation, but the path must be "
                                      "sign-continuous)"
                                    : " does not start where the previous segment ends"));
      }
    }
  }
  RotationPath path;
  path.curve_ = std::move(curve);
  path.options_ = options;
  path.piece_start_deg_.push_back(0.0);
  for (int i = 0; i < path.curve_.SegmentCount(); ++i) {
    path.segment_first_piece_.push_back(path.pieces_.size());
    const double whole = path.Integrate(i, 0.0, 1.0);
    if (whole == 0.0) {  // the segment rests at one orientation
      path.pieces_.push_back({i, 0.0, 1.0});
      path.piece_start_deg_.push_back(path.piece_start_deg_.back());
      continue;
    }
    path.Build(i, 0.0, 1.0, 0, options.relative_tolerance * whole);
  }
  path.segment_first_piece_.push_back(path.pieces_.size());
  return path;
}

double RotationPath::Speed(int segment, double t) const {
  const Bezier4& seg = curve_.segment(segment);
  const Eigen::Vector4d b = seg.Evaluate(t), d = seg.Derivative(t);
  const double n = b.norm();
  const Eigen::Vector4d q = b / n;
  return kDegPerSphereRadian * (d - q.dot(d) * q).norm() / n;
}

double RotationPath::Integrate(int segment, double t0, double t1) const {
  return internal::GaussLegendre8([&](double t) { return Speed(segment, t); }, t0, t1);
}

void RotationPath::Build(int segment, double t0, double t1, int depth, double tolerance) {
  const double whole = Integrate(segment, t0, t1);
  const double mid = 0.5 * (t0 + t1);
  const double left = Integrate(segment, t0, mid), right = Integrate(segment, mid, t1);
  const double discrepancy = std::abs(whole - (left + right));
  if (discrepancy <= tolerance * (t1 - t0) || depth >= options_.max_depth) {
    // Two pieces: each half's quadrature is what A uses inside it.
    quadrature_error_deg_ += discrepancy;
    pieces_.push_back({segment, t0, mid});
    piece_start_deg_.push_back(piece_start_deg_.back() + left);
    pieces_.push_back({segment, mid, t1});
    piece_start_deg_.push_back(piece_start_deg_.back() + right);
    return;
  }
  Build(segment, t0, mid, depth + 1, tolerance);
  Build(segment, mid, t1, depth + 1, tolerance);
}

CurveParameter RotationPath::ToSegmentParameter(double u) const {
  const int i = curve_.Locate(u);
  return {i, std::clamp(curve_.LocalParameter(i, u), 0.0, 1.0)};
}

double RotationPath::ToCurveParameter(CurveParameter p) const {
  const size_t i = static_cast<size_t>(p.segment);
  return curve_.knots()[i] + p.t * (curve_.knots()[i + 1] - curve_.knots()[i]);
}

double RotationPath::AngleDeg(double u) const { return AngleDeg(ToSegmentParameter(u)); }

double RotationPath::AngleDeg(CurveParameter p) const {
  const size_t first = segment_first_piece_[static_cast<size_t>(p.segment)];
  const size_t last = segment_first_piece_[static_cast<size_t>(p.segment) + 1];
  size_t k = first;
  while (k + 1 < last && pieces_[k].t1 <= p.t) ++k;  // pieces of one segment: few
  const Piece& piece = pieces_[k];
  const double start = piece_start_deg_[k];
  if (p.t <= piece.t0) return start;
  return start + Integrate(p.segment, piece.t0, std::min(p.t, piece.t1));
}

CurveParameter RotationPath::Inverse(double s) const {
  MOCAP_CHECK(!pieces_.empty(), "A⁻¹ of an empty rotation path");
  if (!(s > 0.0)) s = 0.0;  // NaN too
  if (s >= LengthDeg()) return {curve_.SegmentCount() - 1, 1.0};
  // The last piece whose start is <= s (past every flat piece at s).
  const auto it = std::upper_bound(piece_start_deg_.begin(), piece_start_deg_.end() - 1, s);
  const size_t k = static_cast<size_t>(it - piece_start_deg_.begin()) - 1;
  const Piece& piece = pieces_[k];
  const double start = piece_start_deg_[k], length = piece_start_deg_[k + 1] - start;
  if (length <= 0.0) return {piece.segment, piece.t1};
  const double target = s - start;
  double lo = piece.t0, hi = piece.t1;
  double t = piece.t0 + (piece.t1 - piece.t0) * (target / length);
  const double tolerance = 1e-14 * std::max(LengthDeg(), 1e-300);
  for (int step = 0; step < kMaxNewtonSteps; ++step) {
    const double f = Integrate(piece.segment, piece.t0, t) - target;
    if (std::abs(f) <= tolerance) break;
    (f > 0.0 ? hi : lo) = t;
    const double speed = Speed(piece.segment, t);
    double next = speed > 0.0 ? t - f / speed : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (next == t) break;
    t = next;
  }
  return {piece.segment, t};
}

Eigen::Vector4d RotationPath::UnitQuaternion(CurveParameter p) const {
  return curve_.segment(p.segment).Evaluate(p.t).normalized();
}

double RotationPath::SpeedDeg(CurveParameter p) const { return Speed(p.segment, p.t); }

Eigen::Vector3d RotationPath::TurnAxis(CurveParameter p) const {
  const Bezier4& seg = curve_.segment(p.segment);
  const Eigen::Vector4d b = seg.Evaluate(p.t), d = seg.Derivative(p.t);
  const Eigen::Vector4d q = b.normalized();
  const Eigen::Vector4d tangent = d - q.dot(d) * q;
  const Eigen::Quaterniond w = ToQuaternion(tangent) * ToQuaternion(q).conjugate();
  const Eigen::Vector3d axis = w.vec();
  const double n = axis.norm();
  return n > 0.0 ? Eigen::Vector3d(axis / n) : Eigen::Vector3d::Zero();
}

}  // namespace mocap
