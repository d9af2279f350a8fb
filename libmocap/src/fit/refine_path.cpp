#include "mocap/fit/refine_path.h"

#include <ceres/ceres.h>
#include <ceres/sphere_manifold.h>
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>

#include "fit/projection.h"

namespace mocap {
namespace {

using Vec = Eigen::Vector3d;

// A segment's samples folded into its cost: sum_i w_i |sum_j B_j(u_i) b_j - p_i|^2 equals
// |S (b - o) - H|^2 plus a constant the solve does not need, with
// M = sum_i w_i beta_i beta_i^T = V L V^T, S = L^(1/2) V^T and
// H = L^(-1/2) V^T sum_i w_i beta_i (p_i - o)^T (rows of H: the 4 eigen-directions;
// columns: x, y, z). `origin` o keeps the numbers small.
struct FoldedSamples {
  Eigen::Matrix4d s = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 4, 3> h = Eigen::Matrix<double, 4, 3>::Zero();
  Vec origin = Vec::Zero();
};

// Segment k's cost on (P_k, d_out, a, c, d_in, P_{k+1}): control points P_k, P_k + a d_out,
// P_{k+1} - c d_in, P_{k+1}.
class SegmentCost final : public ceres::SizedCostFunction<12, 3, 3, 1, 1, 3, 3> {
 public:
  explicit SegmentCost(const FoldedSamples* folded) : folded_(folded) {}

  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Vec> p0(x[0]), d0(x[1]), d1(x[4]), p1(x[5]);
    const double a = x[2][0], c = x[3][0];
    Eigen::Matrix<double, 4, 3> b;
    b.row(0) = (p0 - folded_->origin).transpose();
    b.row(1) = (p0 + a * d0 - folded_->origin).transpose();
    b.row(2) = (p1 - c * d1 - folded_->origin).transpose();
    b.row(3) = (p1 - folded_->origin).transpose();
    const Eigen::Matrix4d& s = folded_->s;
    // Residual (r, axis) at index 3 r + axis.
    Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> r(residuals);
    r = s * b - folded_->h;
    if (jacobians == nullptr) return true;
    // d r(row, axis) / d b(j, axis) = s(row, j), the same for every axis. Row 3 row + axis
    // of each block; the point blocks are diagonal in the axis, the others scale a vector.
    const double* d0p = x[1];
    const double* d1p = x[4];
    for (int row = 0; row < 4; ++row) {
      const double s0 = s(row, 0), s1 = s(row, 1), s2 = s(row, 2), s3 = s(row, 3);
      for (int axis = 0; axis < 3; ++axis) {
        const int r = 3 * row + axis;
        if (jacobians[0] != nullptr) {
          double* j = jacobians[0] + 3 * r;
          j[0] = j[1] = j[2] = 0.0;
          j[axis] = s0 + s1;
        }
        if (jacobians[1] != nullptr) {
          double* j = jacobians[1] + 3 * r;
          j[0] = j[1] = j[2] = 0.0;
          j[axis] = s1 * a;
        }
        if (jacobians[2] != nullptr) jacobians[2][r] = s1 * d0p[axis];
        if (jacobians[3] != nullptr) jacobians[3][r] = -s2 * d1p[axis];
        if (jacobians[4] != nullptr) {
          double* j = jacobians[4] + 3 * r;
          j[0] = j[1] = j[2] = 0.0;
          j[axis] = -s2 * c;
        }
        if (jacobians[5] != nullptr) {
          double* j = jacobians[5] + 3 * r;
          j[0] = j[1] = j[2] = 0.0;
          j[axis] = s2 + s3;
        }
      }
    }
    return true;
  }

 private:
  const FoldedSamples* folded_;
};

// Pulls a tangent length weakly towards its starting value.
class LengthPrior final : public ceres::SizedCostFunction<1, 1> {
 public:
  LengthPrior(double start, double weight) : start_(start), weight_(weight) {}
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    residuals[0] = weight_ * (x[0][0] - start_);
    if (jacobians != nullptr && jacobians[0] != nullptr) jacobians[0][0] = weight_;
    return true;
  }

 private:
  double start_, weight_;
};

// The path in the refinement's parameters.
struct PathParameters {
  std::vector<Vec> joints;           // K + 1
  std::vector<Vec> directions;       // unit; shared at smooth joints, two at corners
  std::vector<int> out_dir, in_dir;  // per segment: direction leaving P_k, entering P_{k+1}
  std::vector<double> a, c;          // per segment: tangent lengths

  Bezier3 Segment(size_t k) const {
    const Vec& p0 = joints[k];
    const Vec& p1 = joints[k + 1];
    return Bezier3{{p0, p0 + a[k] * directions[static_cast<size_t>(out_dir[k])],
                    p1 - c[k] * directions[static_cast<size_t>(in_dir[k])], p1}};
  }
  std::vector<Bezier3> Segments() const {
    std::vector<Bezier3> out(a.size());
    for (size_t k = 0; k < a.size(); ++k) out[k] = Segment(k);
    return out;
  }
};

// Unit direction of v, or `fallback` when v is (almost) zero.
Vec UnitOr(const Vec& v, const Vec& fallback) {
  const double n = v.norm();
  return n > 1e-12 ? Vec(v / n) : fallback;
}

PathParameters FromSegments(const std::vector<Bezier3>& segments) {
  const size_t count = segments.size();
  PathParameters p;
  p.joints.resize(count + 1);
  p.out_dir.resize(count);
  p.in_dir.resize(count);
  p.a.resize(count);
  p.c.resize(count);
  for (size_t k = 0; k < count; ++k) {
    const Bezier3& b = segments[k];
    p.joints[k] = b.b[0];
    p.joints[k + 1] = b.b[3];
    p.a[k] = (b.b[1] - b.b[0]).norm();
    p.c[k] = (b.b[3] - b.b[2]).norm();
  }
  for (size_t k = 0; k < count; ++k) {
    const Bezier3& b = segments[k];
    const Vec chord = UnitOr(b.b[3] - b.b[0], Vec::UnitX());
    const Vec out = UnitOr(b.b[1] - b.b[0], UnitOr(b.b[2] - b.b[0], chord));
    const Vec in = UnitOr(b.b[3] - b.b[2], UnitOr(b.b[3] - b.b[1], chord));
    // Share the direction with the previous segment's entry when the joint is smooth (or
    // one side has no tangent of its own).
    if (k > 0) {
      const Vec& before = p.directions[static_cast<size_t>(p.in_dir[k - 1])];
      const bool degenerate = p.a[k] <= 1e-12 || p.c[k - 1] <= 1e-12;
      if (degenerate || before.dot(out) > 1.0 - 1e-9) {
        p.out_dir[k] = p.in_dir[k - 1];
      } else {
        p.out_dir[k] = static_cast<int>(p.directions.size());
        p.directions.push_back(out);
      }
    } else {
      p.out_dir[k] = 0;
      p.directions.push_back(out);
    }
    p.in_dir[k] = static_cast<int>(p.directions.size());
    p.directions.push_back(in);
  }
  return p;
}

double Huber(double d, double delta) { return d <= delta ? d * d : 2 * delta * d - delta * delta; }

// Control-polygon length of a segment.
double PolygonLength(const Bezier3& b) {
  return (b.b[1] - b.b[0]).norm() + (b.b[2] - b.b[1]).norm() + (b.b[3] - b.b[2]).norm();
}

// One refinement: the problem over the segmentation's parameters, its rounds of solves,
// the reverts that keep the guarantees, and the refined segmentation.
class Refinement {
 public:
  Refinement(const Eigen::MatrixX3d& samples, const std::vector<double>& weights,
             const RefinePathOptions& options, const PathSegmentation& seg)
      : samples_(samples),
        weights_(weights),
        options_(options),
        seg_(seg),
        n_(static_cast<size_t>(samples.rows())),
        original_(seg.path.segments()),
        count_(original_.size()),
        params_(FromSegments(original_)),
        start_(params_),
        delta_(options.noise_sigma_mm ? options.huber_sigmas * *options.noise_sigma_mm : 0.0),
        folded_(count_),
        problem_(ProblemOptions()),
        distance_(seg.distance_mm),
        t_(seg.t) {
    // Samples of segment k: first_sample[k] up to first_sample[k + 1] (they are in order).
    first_sample_.assign(count_ + 1, n_);
    for (size_t i = n_; i-- > 0;) first_sample_[static_cast<size_t>(seg_.segment_of[i])] = i;
    for (size_t k = count_; k-- > 0;)
      first_sample_[k] = std::min(first_sample_[k], first_sample_[k + 1]);
  }

  void BuildProblem();
  void Solve();
  void KeepGuarantees();
  // The last step: the refinement written into `seg` (the segmentation it started from,
  // owned by the caller): no copy of the per-sample vectors.
  void WriteInto(PathSegmentation* seg) &&;
  double RobustCost() const;

  RefineReport report;

 private:
  static ceres::Problem::Options ProblemOptions() {
    ceres::Problem::Options o;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return o;
  }
  double WeightOf(size_t i) const { return weights_.empty() ? 1.0 : weights_[i]; }
  void Fold();
  void FoldSegment(size_t k);
  std::vector<char> Violations(const std::vector<char>& reverted);
  void Revert(size_t k);

  const Eigen::MatrixX3d& samples_;
  const std::vector<double>& weights_;
  const RefinePathOptions& options_;
  const PathSegmentation& seg_;
  const size_t n_;
  const std::vector<Bezier3> original_;
  const size_t count_;
  PathParameters params_;
  const PathParameters start_;
  const double delta_;  // Huber's threshold (mm); 0: plain least squares
  std::vector<FoldedSamples> folded_;
  ceres::SphereManifold<3> sphere_;  // outlives the problem, which does not own it
  ceres::Problem problem_;
  std::vector<double> distance_;
  std::vector<double> t_;
  std::vector<size_t> first_sample_;
  std::vector<PowerCubic> original_power_;  // original_ for the ratios, made when first needed
  std::vector<double> ratio_;               // the ratios between samples the last check measured
  bool ratio_current_ = false;              // ratio_ is of the path and parameters as they are now
};

double Refinement::RobustCost() const {
  double sum = 0;
  for (size_t i = 0; i < n_; ++i) {
    const double d = distance_[i];
    sum += WeightOf(i) * (delta_ > 0 ? Huber(d, delta_) : d * d);
  }
  return sum;
}

// The problem: one block per segment, its samples folded in (refolded every round).
void Refinement::BuildProblem() {
  for (size_t k = 0; k < count_; ++k) {
    double* dir_out = params_.directions[static_cast<size_t>(params_.out_dir[k])].data();
    double* dir_in = params_.directions[static_cast<size_t>(params_.in_dir[k])].data();
    problem_.AddResidualBlock(new SegmentCost(&folded_[k]), nullptr, params_.joints[k].data(),
                              dir_out, &params_.a[k], &params_.c[k], dir_in,
                              params_.joints[k + 1].data());
    if (options_.length_prior > 0) {
      problem_.AddResidualBlock(new LengthPrior(start_.a[k], options_.length_prior), nullptr,
                                &params_.a[k]);
      problem_.AddResidualBlock(new LengthPrior(start_.c[k], options_.length_prior), nullptr,
                                &params_.c[k]);
    }
    // Lengths between zero and the chord (or half as much again as they were): with aligned
    // tangents, longer ones would turn back on themselves.
    const double chord = (start_.joints[k + 1] - start_.joints[k]).norm();
    problem_.SetParameterLowerBound(&params_.a[k], 0, 0.0);
    problem_.SetParameterLowerBound(&params_.c[k], 0, 0.0);
    problem_.SetParameterUpperBound(&params_.a[k], 0, std::max(chord, 1.5 * start_.a[k]));
    problem_.SetParameterUpperBound(&params_.c[k], 0, std::max(chord, 1.5 * start_.c[k]));
  }
  for (Vec& d : params_.directions) problem_.SetManifold(d.data(), &sphere_);
  // Corners (two directions) stay where the segmentation put them: free, a corner joint
  // could slide outwards, growing a hairpin that the samples beside it cannot see.
  for (size_t k = 1; k < count_; ++k) {
    if (params_.out_dir[k] != params_.in_dir[k - 1])
      problem_.SetParameterBlockConstant(params_.joints[k].data());
  }
}

// Folds each segment's samples with their Huber weights at the current distances. The
// segments are folded in parallel, each from its own samples in order (they are
// consecutive: first_sample_), so the sums are the same to the bit as one pass.
void Refinement::Fold() {
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<size_t>(0, count_, 64),
                            [&](const oneapi::tbb::blocked_range<size_t>& range) {
                              for (size_t k = range.begin(); k != range.end(); ++k) FoldSegment(k);
                            });
}

void Refinement::FoldSegment(size_t k) {
  FoldedSamples& f = folded_[k];
  f = FoldedSamples{};
  f.origin = params_.joints[k];
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 4, 3> g = Eigen::Matrix<double, 4, 3>::Zero();
  for (size_t i = first_sample_[k]; i < first_sample_[k + 1]; ++i) {
    double w = WeightOf(i);
    if (delta_ > 0 && distance_[i] > delta_) w *= delta_ / distance_[i];
    const Eigen::Vector4d beta = CubicBernstein(t_[i]);
    const Vec p = samples_.row(static_cast<Eigen::Index>(i)).transpose() - f.origin;
    m.noalias() += w * beta * beta.transpose();
    g.noalias() += w * beta * p.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(m);
  const Eigen::Vector4d lambda = eigen.eigenvalues();
  const double floor = 1e-12 * std::max(lambda.maxCoeff(), 1e-300);
  const Eigen::Matrix<double, 4, 3> vg = eigen.eigenvectors().transpose() * g;
  for (int r = 0; r < 4; ++r) {
    if (lambda[r] > floor) {
      const double root = std::sqrt(lambda[r]);
      f.s.row(r) = root * eigen.eigenvectors().col(r).transpose();
      f.h.row(r) = vg.row(r) / root;
    }
  }
}

// The rounds: fold, one Ceres solve, new closest points and distances on the refined path.
void Refinement::Solve() {
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options_.max_solver_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  for (int round = 0; round < options_.rounds; ++round) {
    Fold();
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem_, &summary);
    report.solver_iterations += static_cast<int>(summary.iterations.size());
    report.termination = ceres::TerminationTypeToString(summary.termination_type);
    report.solver_message = summary.message;
    internal::MeasureDistances(params_.Segments(), samples_, seg_.segment_of, &t_, &distance_);
  }
}

// The segments (not yet reverted) that break a guarantee: the rule between samples, a
// control polygon grown by a quarter, a sample beyond the tolerance.
//
// The rule between samples holds where an interval's ratio is within max_arc_ratio, or
// within the segmentation's own ratio there (a two-sample segment whose handles could not
// be shortened enough is left as it was); that ratio is measured only for the few
// intervals over max_arc_ratio.
std::vector<char> Refinement::Violations(const std::vector<char>& reverted) {
  std::vector<char> violates(count_, 0);
  if (options_.max_arc_ratio > 0 && n_ > 1) {
    const std::vector<Bezier3> now = params_.Segments();
    std::vector<PowerCubic> power(now.begin(), now.end());
    ratio_ = internal::BetweenSampleRatios(power, now, samples_, seg_.segment_of, t_,
                                           options_.tolerance_mm);
    ratio_current_ = true;
    const std::vector<double>& ratio = ratio_;
    if (original_power_.empty())
      original_power_ = std::vector<PowerCubic>(original_.begin(), original_.end());
    for (size_t i = 0; i + 1 < n_; ++i) {
      if (ratio[i] <= options_.max_arc_ratio) continue;
      const double segmented = internal::BetweenSampleRatio(
          original_power_, original_, samples_, seg_.segment_of, seg_.t, options_.tolerance_mm, i);
      if (ratio[i] <= std::max(options_.max_arc_ratio, segmented)) continue;
      for (size_t k :
           {static_cast<size_t>(seg_.segment_of[i]), static_cast<size_t>(seg_.segment_of[i + 1])}) {
        if (!reverted[k] && !violates[k]) {
          violates[k] = 1;
          ++report.loop_reverted_segments;
        }
      }
    }
  }
  for (size_t k = 0; k < count_; ++k) {
    if (!reverted[k] && PolygonLength(params_.Segment(k)) >
                            1.25 * PolygonLength(original_[k]) + options_.tolerance_mm) {
      violates[k] = 1;
    }
  }
  for (size_t i = 0; i < n_; ++i) {
    if (distance_[i] > options_.tolerance_mm) {
      const size_t k = static_cast<size_t>(seg_.segment_of[i]);
      if (!reverted[k]) violates[k] = 1;
    }
  }
  return violates;
}

// Puts segment k back to its segmented shape: joints, directions, lengths, parameters.
void Refinement::Revert(size_t k) {
  ++report.reverted_segments;
  ratio_current_ = false;
  params_.joints[k] = start_.joints[k];
  params_.joints[k + 1] = start_.joints[k + 1];
  params_.directions[static_cast<size_t>(params_.out_dir[k])] =
      start_.directions[static_cast<size_t>(start_.out_dir[k])];
  params_.directions[static_cast<size_t>(params_.in_dir[k])] =
      start_.directions[static_cast<size_t>(start_.in_dir[k])];
  params_.a[k] = start_.a[k];
  params_.c[k] = start_.c[k];
  for (size_t i = first_sample_[k]; i < first_sample_[k + 1]; ++i) t_[i] = seg_.t[i];
}

// Keep the tolerance: put violating segments back, with their joints and directions, and
// check the neighbours that share them, until nothing violates. A segment whose control
// polygon grew by a quarter (a loop the samples beside it cannot see) violates too.
void Refinement::KeepGuarantees() {
  std::vector<char> reverted(count_, 0);
  for (;;) {
    const std::vector<char> violates = Violations(reverted);
    if (std::none_of(violates.begin(), violates.end(), [](char v) { return v != 0; })) break;
    for (size_t k = 0; k < count_; ++k) {
      if (!violates[k]) continue;
      reverted[k] = 1;
      Revert(k);
    }
    internal::MeasureDistances(params_.Segments(), samples_, seg_.segment_of, &t_, &distance_);
    // Every segment reverted gives back the segmentation, which meets the tolerance.
    if (std::all_of(reverted.begin(), reverted.end(), [](char r) { return r != 0; })) break;
  }
}

// The refined segmentation: path, sample parameters, distances, max error and arc ratio.
void Refinement::WriteInto(PathSegmentation* seg) && {
  PathSegmentation& out = *seg;
  out.path = PiecewiseBezier3(params_.Segments());
  out.t = std::move(t_);
  out.distance_mm = std::move(distance_);
  out.max_error_mm = *std::max_element(out.distance_mm.begin(), out.distance_mm.end());
  if (n_ > 1) {
    if (!ratio_current_) {  // else the last check measured this path, these parameters
      const std::vector<Bezier3>& now = out.path.segments();
      std::vector<PowerCubic> power(now.begin(), now.end());
      ratio_ = internal::BetweenSampleRatios(power, now, samples_, out.segment_of, out.t,
                                             options_.tolerance_mm);
    }
    out.max_arc_ratio = *std::max_element(ratio_.begin(), ratio_.end());
  }
}

}  // namespace

Status RefinePathOptions::Validate() const {
  auto invalid = [](const char* what) { return Status(ErrorCode::kInvalidArgument, what); };
  if (!(tolerance_mm > 0) || !std::isfinite(tolerance_mm))
    return invalid("tolerance_mm must be a finite positive number of mm");
  if (noise_sigma_mm && (!(*noise_sigma_mm > 0) || !std::isfinite(*noise_sigma_mm)))
    return invalid("noise_sigma_mm, when given, must be a finite positive number of mm");
  if (rounds < 0 || rounds > 100) return invalid("rounds must be from 0 to 100");
  if (max_solver_iterations < 1 || max_solver_iterations > 1000)
    return invalid("max_solver_iterations must be from 1 to 1000");
  if (!(huber_sigmas > 0) || !std::isfinite(huber_sigmas))
    return invalid("huber_sigmas must be a finite positive number");
  if (!(length_prior >= 0) || !std::isfinite(length_prior))
    return invalid("length_prior must be finite and >= 0 (0 turns it off)");
  if (!(max_arc_ratio >= 0) || !std::isfinite(max_arc_ratio))
    return invalid("max_arc_ratio must be finite and >= 0 (0 turns the check off)");
  return Status::Ok();
}

Result<RefinedPath> RefinePath(const Eigen::MatrixX3d& samples, PathSegmentation segmentation,
                               const std::vector<double>& weights,
                               const RefinePathOptions& options) {
  if (Status valid = options.Validate(); !valid.ok()) return valid;
  const size_t n = static_cast<size_t>(samples.rows());
  if (segmentation.segment_of.size() != n || segmentation.t.size() != n)
    return Status(ErrorCode::kInvalidArgument, "the segmentation does not belong to these samples");
  if (!weights.empty() && weights.size() != n)
    return Status(ErrorCode::kInvalidArgument, "one weight per sample is needed");
  RefinedPath out;
  if (segmentation.path.SegmentCount() == 0 || options.rounds <= 0) {
    out.segmentation = std::move(segmentation);
    return out;
  }
  Refinement refinement(samples, weights, options, segmentation);
  refinement.BuildProblem();
  refinement.report.cost_before = refinement.RobustCost();
  refinement.Solve();
  refinement.KeepGuarantees();
  refinement.report.cost_after = refinement.RobustCost();
  out.report = refinement.report;
  std::move(refinement).WriteInto(&segmentation);
  out.segmentation = std::move(segmentation);
  return out;
}

}  // namespace mocap
