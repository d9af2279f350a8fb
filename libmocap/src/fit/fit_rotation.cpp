#include "mocap/fit/fit_rotation.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <string>

#include "fit/local_quadratic.h"
#include "mocap/fit/fit_graph.h"
#include "mocap/fit/isotonic.h"
#include "mocap/fit/noise.h"
#include "mocap/fit/rotation_noise.h"

namespace mocap {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

std::string Text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

// The valid samples, normalised and sign-continuous.
struct Samples {
  std::vector<Eigen::Vector4d> q;
  std::vector<double> t;
  int flips = 0;
  int size() const { return static_cast<int>(q.size()); }
};

// A joint of Q: its unit quaternion and the direction Q leaves it in (unit, tangent to S³).
struct Anchor {
  Eigen::Vector4d q;
  Eigen::Vector4d direction;
};

Eigen::Vector4d FromRotationVectorDeg(const Eigen::Vector3d& r_deg) {
  const double angle = r_deg.norm() * kDegToRad;
  if (angle == 0.0) return Eigen::Vector4d(1, 0, 0, 0);
  return ToWxyz(Eigen::Quaterniond(Eigen::AngleAxisd(angle, r_deg.normalized())));
}

// A unit tangent direction at q: v with its component along q removed, or zero.
Eigen::Vector4d TangentDirection(const Eigen::Vector4d& q, const Eigen::Vector4d& v) {
  const Eigen::Vector4d p = v - q.dot(v) * q;
  const double n = p.norm();
  return n > 1e-14 ? Eigen::Vector4d(p / n) : Eigen::Vector4d::Zero();
}

// Section 3 of the header: a local quadratic fit of the rotation vectors log(q_k* q_j)
// against time around sample k.
Anchor LocalFit(const Samples& s, int k, int half_window, double tolerance_deg) {
  const int lo = std::max(0, k - half_window), hi = std::min(s.size() - 1, k + half_window);
  const Eigen::Quaterniond qk = ToQuaternion(s.q[static_cast<size_t>(k)]);
  const int m = hi - lo + 1;
  Eigen::MatrixXd design(m, 3);
  Eigen::MatrixX3d values(m, 3);
  for (int j = lo; j <= hi; ++j) {
    const double tau = s.t[static_cast<size_t>(j)] - s.t[static_cast<size_t>(k)];
    design.row(j - lo) << 1.0, tau, tau * tau;
    values.row(j - lo) =
        RotationVectorDeg(ToWxyz(qk.conjugate() * ToQuaternion(s.q[static_cast<size_t>(j)])))
            .transpose();
  }
  Eigen::Vector3d offset = Eigen::Vector3d::Zero(), rate = Eigen::Vector3d::Zero();
  if (m >= 3) {
    const Eigen::MatrixXd coefficients = design.colPivHouseholderQr().solve(values);
    offset = coefficients.row(0).transpose();
    rate = coefficients.row(1).transpose();
  } else if (m == 2) {
    const int other = lo == k ? hi : lo;
    rate = values.row(other - lo).transpose() / design(other - lo, 1);
  }
  Anchor a;
  a.q = ToWxyz(qk * ToQuaternion(FromRotationVectorDeg(offset))).normalized();
  if (RotationAngleDeg(a.q, s.q[static_cast<size_t>(k)]) > tolerance_deg) {
    a.q = s.q[static_cast<size_t>(k)];
  }
  if (a.q.dot(s.q[static_cast<size_t>(k)]) < 0.0) a.q = -a.q;
  // dq/dt = q (0, omega_body) / 2.
  const Eigen::Vector3d omega = rate * kDegToRad;
  const Eigen::Quaterniond w(0.0, omega.x(), omega.y(), omega.z());
  a.direction = TangentDirection(a.q, ToWxyz(ToQuaternion(a.q) * w));
  return a;
}

bool InOneHemisphere(const Bezier4& seg) {
  const Eigen::Vector4d sum = seg.b[0] + seg.b[1] + seg.b[2] + seg.b[3];
  const double n = sum.norm();
  if (!(n > 0.0)) return false;
  for (const Eigen::Vector4d& b : seg.b) {
    if (!(b.dot(sum) / n > 1e-9)) return false;
  }
  return true;
}

// One cubic through two anchors, fitted to the samples i..j.
struct SegmentFit {
  Bezier4 segment;
  std::vector<double> u;  // per sample i..j
  double max_error_deg = 0.0;
  double mean_square_deg2 = 0.0;  // of the interior samples' errors
  int worst = -1;                 // sample index
  bool hemisphere = true;
};

class Segmenter {
 public:
  Segmenter(const Samples& s, const RotationFitOptions& o, double tolerance_deg, double sigma_deg)
      : s_(s), o_(o), tolerance_(tolerance_deg), sigma_(o.noise_test ? sigma_deg : 0.0) {}

  // Segments of Q in order, and each sample's segment and local parameter.
  void Run() {
    segment_of_.assign(static_cast<size_t>(s_.size()), 0);
    u_.assign(static_cast<size_t>(s_.size()), 0.0);
    const int last = s_.size() - 1;
    Fit(0, last, LocalFit(s_, 0, o_.anchor_half_window, tolerance_),
        LocalFit(s_, last, o_.anchor_half_window, tolerance_));
    segment_of_[static_cast<size_t>(last)] = static_cast<int>(segments_.size()) - 1;
    u_[static_cast<size_t>(last)] = 1.0;
  }

  std::vector<Bezier4> segments_;
  std::vector<int> segment_of_;
  std::vector<double> u_;
  std::vector<int> joints_;  // sample indices at the joints, first and last included
  double max_error_deg_ = 0.0;

 private:
  void Fit(int i, int j, const Anchor& a, const Anchor& b) {
    SegmentFit f = FitOne(i, j, a, b);
    // A joint that turns back along its path: a cusp, the path goes out and comes back.
    if (const int turn = Reversal(f, i, j); turn > i && turn < j) {
      Anchor cusp = LocalFit(s_, turn, o_.anchor_half_window, tolerance_);
      cusp.direction.setZero();  // each side leaves along its own chord
      Fit(i, turn, a, cusp);
      Fit(turn, j, cusp, b);
      return;
    }
    if ((f.max_error_deg > tolerance_ || !f.hemisphere || !LooksLikeNoise(f, j - i - 1)) &&
        j - i >= 2) {
      int k = f.worst;
      if (k <= i || k >= j) k = (i + j) / 2;
      const Anchor mid = LocalFit(s_, k, o_.anchor_half_window, tolerance_);
      Fit(i, k, a, mid);
      Fit(k, j, mid, b);
      return;
    }
    const int index = static_cast<int>(segments_.size());
    segments_.push_back(f.segment);
    joints_.push_back(i);
    for (int k = i; k < j; ++k) {
      segment_of_[static_cast<size_t>(k)] = index;
      u_[static_cast<size_t>(k)] = f.u[static_cast<size_t>(k - i)];
    }
    max_error_deg_ = std::max(max_error_deg_, f.max_error_deg);
    if (j == s_.size() - 1) joints_.push_back(j);
  }

  // The sample where the motion turns back along the segment: the samples' parameters run
  // back from their running maximum by more than graph_tolerance_fraction of the tolerance
  // in angle (S, which never decreases, could not follow); -1 when they do not.
  int Reversal(const SegmentFit& f, int i, int j) const {
    int best = i;
    for (int k = i + 1; k <= j; ++k) {
      const double u = f.u[static_cast<size_t>(k - i)], top = f.u[static_cast<size_t>(best - i)];
      if (u >= top) {
        best = k;
      } else if (RotationAngleDeg(f.segment.Evaluate(top).normalized(),
                                  f.segment.Evaluate(u).normalized()) >
                 o_.graph_tolerance_fraction * tolerance_) {
        return best;
      }
    }
    return -1;
  }

  // The residuals of m interior samples look like noise: their mean square at most
  // 2 sigma² (1 + 2.5 / sqrt(m)) (the two axes across the path; along it the parameters
  // absorb the noise), as SegmentPath's test for markers.
  bool LooksLikeNoise(const SegmentFit& f, int m) const {
    if (sigma_ <= 0.0 || m < 3) return true;
    return f.mean_square_deg2 <= 2.0 * sigma_ * sigma_ * (1.0 + 2.5 / std::sqrt(double(m)));
  }

  SegmentFit FitOne(int i, int j, const Anchor& a, const Anchor& b) const {
    SegmentFit f;
    const Eigen::Vector4d &b0 = a.q, &b3 = b.q;
    const double chord = (b3 - b0).norm();
    Eigen::Vector4d t0 = a.direction, t3 = b.direction;  // t3 points forward at b3
    if (t0.squaredNorm() == 0.0) t0 = TangentDirection(b0, b3 - b0);
    if (t3.squaredNorm() == 0.0) t3 = TangentDirection(b3, b3 - b0);
    // Chord-angle parameters.
    f.u.assign(static_cast<size_t>(j - i + 1), 0.0);
    double total = 0.0;
    for (int k = i + 1; k <= j; ++k) {
      total += RotationAngleDeg(s_.q[static_cast<size_t>(k - 1)], s_.q[static_cast<size_t>(k)]);
      f.u[static_cast<size_t>(k - i)] = total;
    }
    for (int k = i; k <= j; ++k) {
      double& u = f.u[static_cast<size_t>(k - i)];
      u = total > 0.0 ? u / total : double(k - i) / (j - i);
    }
    f.u.back() = 1.0;
    for (int pass = 0;; ++pass) {
      f.segment = Handles(i, j, b0, b3, t0, t3, chord, f.u);
      f.hemisphere = InOneHemisphere(f.segment);
      if (!f.hemisphere) {  // shorter handles, then none
        f.segment = Bezier4{{b0, b0 + chord / 3.0 * t0, b3 - chord / 3.0 * t3, b3}};
        f.hemisphere = InOneHemisphere(f.segment);
        if (!f.hemisphere) f.segment = Bezier4{{b0, b0, b3, b3}};
        f.hemisphere = InOneHemisphere(f.segment);
      }
      Errors(i, j, &f);
      if (f.max_error_deg <= tolerance_ || pass >= o_.max_reparameterizations ||
          f.max_error_deg > 4.0 * tolerance_)
        return f;
      Reparameterize(i, j, &f);
    }
  }

  // Schneider's least-squares handle lengths along the fixed directions, capped at the
  // chord; chord / 3 where the system is singular or gives a non-positive length.
  Bezier4 Handles(int i, int j, const Eigen::Vector4d& b0, const Eigen::Vector4d& b3,
                  const Eigen::Vector4d& t0, const Eigen::Vector4d& t3, double chord,
                  const std::vector<double>& u) const {
    Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
    Eigen::Vector2d x = Eigen::Vector2d::Zero();
    for (int k = i; k <= j; ++k) {
      const double v = u[static_cast<size_t>(k - i)], w = 1.0 - v;
      const double B0 = w * w * w, B1 = 3 * w * w * v, B2 = 3 * w * v * v, B3 = v * v * v;
      const Eigen::Vector4d a1 = B1 * t0, a2 = -B2 * t3;
      const Eigen::Vector4d r = s_.q[static_cast<size_t>(k)] - (B0 + B1) * b0 - (B2 + B3) * b3;
      c(0, 0) += a1.dot(a1);
      c(0, 1) += a1.dot(a2);
      c(1, 1) += a2.dot(a2);
      x[0] += r.dot(a1);
      x[1] += r.dot(a2);
    }
    c(1, 0) = c(0, 1);
    double alpha0 = chord / 3.0, alpha3 = chord / 3.0;
    const double det = c.determinant();
    if (std::abs(det) > 1e-12 * std::max(c.norm() * c.norm(), 1e-300)) {
      const Eigen::Vector2d alpha = c.inverse() * x;
      if (alpha[0] > 1e-6 * chord && alpha[1] > 1e-6 * chord) {
        alpha0 = std::min(alpha[0], chord);
        alpha3 = std::min(alpha[1], chord);
      }
    }
    return Bezier4{{b0, b0 + alpha0 * t0, b3 - alpha3 * t3, b3}};
  }

  void Errors(int i, int j, SegmentFit* f) const {
    f->max_error_deg = 0.0;
    f->mean_square_deg2 = 0.0;
    f->worst = -1;
    for (int k = i; k <= j; ++k) {
      const Eigen::Vector4d p = f->segment.Evaluate(f->u[static_cast<size_t>(k - i)]).normalized();
      const double e = RotationAngleDeg(p, s_.q[static_cast<size_t>(k)]);
      if (k > i && k < j) f->mean_square_deg2 += e * e / std::max(1, j - i - 1);
      if (e > f->max_error_deg) {
        f->max_error_deg = e;
        f->worst = k;
      }
    }
  }

  // One Newton step per interior sample on |B(u) - q|².
  void Reparameterize(int i, int j, SegmentFit* f) const {
    for (int k = i + 1; k < j; ++k) {
      double& u = f->u[static_cast<size_t>(k - i)];
      const Eigen::Vector4d d = f->segment.Evaluate(u) - s_.q[static_cast<size_t>(k)];
      const Eigen::Vector4d d1 = f->segment.Derivative(u), d2 = f->segment.SecondDerivative(u);
      const double denominator = d1.dot(d1) + d.dot(d2);
      if (denominator > 0.0) u = std::clamp(u - d.dot(d1) / denominator, 0.0, 1.0);
    }
  }

  const Samples& s_;
  const RotationFitOptions& o_;
  double tolerance_;
  double sigma_;
};

Result<Samples> ValidSamples(const std::vector<double>& times, const Eigen::MatrixX4d& q) {
  if (static_cast<Eigen::Index>(times.size()) != q.rows())
    return Status(ErrorCode::kInvalidArgument, "fit_rotation: " + std::to_string(times.size()) +
                                                   " times for " + std::to_string(q.rows()) +
                                                   " quaternion rows");
  Samples s;
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    if (i > 0 && !(times[static_cast<size_t>(i)] > times[static_cast<size_t>(i - 1)]))
      return Status(ErrorCode::kInvalidArgument, "fit_rotation: time " + std::to_string(i) + " (" +
                                                     Text(times[static_cast<size_t>(i)]) +
                                                     " s) is not after the one before");
    Eigen::Vector4d v = q.row(i).transpose();
    if (!v.allFinite()) continue;  // a gap
    const double n = v.norm();
    if (!(n > 1e-12))
      return Status(ErrorCode::kInvalidArgument, "fit_rotation: row " + std::to_string(i) +
                                                     " is not a rotation (norm " + Text(n) + ")");
    v /= n;
    if (!s.q.empty() && v.dot(s.q.back()) < 0.0) {
      v = -v;
      ++s.flips;
    }
    s.q.push_back(v);
    s.t.push_back(times[static_cast<size_t>(i)]);
  }
  if (s.size() < 2)
    return Status(
        ErrorCode::kInvalidArgument,
        "fit_rotation: needs at least two valid samples, got " + std::to_string(s.size()));
  return s;
}

}  // namespace

Status RotationFitOptions::Validate() const {
  if (tolerance_deg && !(std::isfinite(*tolerance_deg) && *tolerance_deg > 0.0))
    return {ErrorCode::kInvalidArgument,
            "tolerance_deg must be a finite positive angle, got " + Text(*tolerance_deg)};
  if (!(std::isfinite(tolerance_floor_deg) && tolerance_floor_deg >= 0.0))
    return {ErrorCode::kInvalidArgument,
            "tolerance_floor_deg must be finite and >= 0, got " + Text(tolerance_floor_deg)};
  if (anchor_half_window < 1 || anchor_half_window > 1000)
    return {ErrorCode::kInvalidArgument,
            "anchor_half_window must lie in [1, 1000], got " + std::to_string(anchor_half_window)};
  if (max_reparameterizations < 0 || max_reparameterizations > 20)
    return {ErrorCode::kInvalidArgument, "max_reparameterizations must lie in [0, 20], got " +
                                             std::to_string(max_reparameterizations)};
  if (!(graph_tolerance_fraction > 0.0 && graph_tolerance_fraction <= 1.0))
    return {ErrorCode::kInvalidArgument,
            "graph_tolerance_fraction must lie in (0, 1], got " + Text(graph_tolerance_fraction)};
  if (guarantee_passes < 0 || guarantee_passes > 100)
    return {ErrorCode::kInvalidArgument,
            "guarantee_passes must lie in [0, 100], got " + std::to_string(guarantee_passes)};
  return Status::Ok();
}

Result<RotationFit> FitRotation(const std::vector<double>& times_s,
                                const Eigen::MatrixX4d& quaternions_wxyz,
                                const RotationFitOptions& o) {
  if (Status st = o.Validate(); !st.ok()) return Status(st.code(), "fit_rotation: " + st.message());
  Result<Samples> valid = ValidSamples(times_s, quaternions_wxyz);
  if (!valid.ok()) return valid.status();
  const Samples& s = *valid;
  RotationFitReport report;
  report.samples = s.size();
  report.sign_flips = s.flips;
  report.noise_sigma_deg = EstimateRotationNoise(quaternions_wxyz).sigma_deg;
  const double tolerance =
      o.tolerance_deg ? *o.tolerance_deg
                      : AutomaticTolerance(report.noise_sigma_deg, s.size(), o.tolerance_floor_deg);
  report.tolerance_deg = tolerance;

  // Q.
  Segmenter segmenter(s, o, tolerance, report.noise_sigma_deg);
  segmenter.Run();
  Result<RotationPath> made = RotationPath::Create(PiecewiseBezier4(segmenter.segments_));
  if (!made.ok()) return Status(made.status().code(), "fit_rotation: " + made.status().message());
  const auto path = std::make_shared<const RotationPath>(std::move(made).value());
  report.segments = path->curve().SegmentCount();
  report.max_path_error_deg = segmenter.max_error_deg_;

  // S: the samples' angles along Q, made non-decreasing, keyed at the joints.
  std::vector<double> along(static_cast<size_t>(s.size()));
  for (size_t k = 0; k < along.size(); ++k)
    along[k] = path->AngleDeg(CurveParameter{segmenter.segment_of_[k], segmenter.u_[k]});
  double step_s = std::numeric_limits<double>::infinity();
  for (size_t k = 1; k < s.t.size(); ++k) step_s = std::min(step_s, s.t[k] - s.t[k - 1]);
  std::vector<double> distances =
      IsotonicRegression(internal::SmoothQuadratic(s.t, along, o.anchor_half_window, step_s));
  for (double& d : distances) d = std::clamp(d, 0.0, path->LengthDeg());
  std::set<int> keys(segmenter.joints_.begin(), segmenter.joints_.end());
  GraphFitOptions graph_options;
  graph_options.tolerance_mm = o.graph_tolerance_fraction * tolerance;  // degrees here
  RotationMotion motion;
  std::vector<double> errors(along.size());
  for (int pass = 0;; ++pass) {
    Result<GraphFit> graph =
        FitGraph(s.t, distances, std::vector<int>(keys.begin(), keys.end()), graph_options);
    if (!graph.ok())
      return Status(graph.status().code(), "fit_rotation: " + graph.status().message());
    Result<RotationMotion> m = RotationMotion::Create(path, graph->graph);
    if (!m.ok()) return Status(m.status().code(), "fit_rotation: " + m.status().message());
    motion = std::move(m).value();
    report.graph_keys = graph->report.keys;
    std::vector<int> misses;
    for (size_t k = 0; k < along.size(); ++k) {
      errors[k] = RotationAngleDeg(ToWxyz(motion.Orientation(s.t[k])), s.q[k]);
      if (errors[k] > tolerance) misses.push_back(static_cast<int>(k));
    }
    if (misses.empty() || pass >= o.guarantee_passes) {
      report.misses = static_cast<int64_t>(misses.size());
      break;
    }
    // The orientation guarantee: each miss keyed at its own angle along Q (within the
    // tolerance of its sample), the neighbours moved out of the way.
    for (int k : misses) {
      const double target = along[static_cast<size_t>(k)];
      distances[static_cast<size_t>(k)] = target;
      for (int j = k - 1; j >= 0 && distances[static_cast<size_t>(j)] > target; --j)
        distances[static_cast<size_t>(j)] = target;
      for (int j = k + 1; j < s.size() && distances[static_cast<size_t>(j)] < target; ++j)
        distances[static_cast<size_t>(j)] = target;
      keys.insert(k);
      ++report.pinned_samples;
    }
  }
  double sum = 0.0;
  for (double e : errors) {
    report.max_error_deg = std::max(report.max_error_deg, e);
    sum += e * e;
  }
  report.rms_error_deg = std::sqrt(sum / static_cast<double>(errors.size()));
  return RotationFit{std::move(motion), report};
}

}  // namespace mocap
