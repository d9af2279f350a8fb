#include "mocap/fit/refine_path.h"

#include <ceres/ceres.h>
#include <ceres/sphere_manifold.h>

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

}  // namespace

Result<RefineReport> RefinePath(const Eigen::MatrixX3d& samples, const std::vector<double>& weights,
                                double sigma_mm, double tolerance_mm,
                                const RefinePathOptions& options, PathSegmentation* seg) {
  const size_t n = static_cast<size_t>(samples.rows());
  if (seg == nullptr || seg->segment_of.size() != n || seg->t.size() != n)
    return Status(ErrorCode::kInvalidArgument, "the segmentation does not belong to these samples");
  if (!weights.empty() && weights.size() != n)
    return Status(ErrorCode::kInvalidArgument, "one weight per sample is needed");
  const std::vector<Bezier3> original = seg->path.segments();
  const size_t count = original.size();
  RefineReport report;
  if (count == 0 || options.rounds <= 0) return report;

  PathParameters params = FromSegments(original);
  const PathParameters start = params;
  const double delta = sigma_mm > 0 ? options.huber_sigmas * sigma_mm : 0.0;
  auto weight_of = [&](size_t i) { return weights.empty() ? 1.0 : weights[i]; };
  auto robust_cost = [&](const std::vector<double>& distance) {
    double sum = 0;
    for (size_t i = 0; i < n; ++i)
      sum += weight_of(i) * (delta > 0 ? Huber(distance[i], delta) : distance[i] * distance[i]);
    return sum;
  };

  // The problem: one block per segment, its samples folded in (refolded every round).
  std::vector<FoldedSamples> folded(count);
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::SphereManifold<3> sphere;
  for (size_t k = 0; k < count; ++k) {
    double* dir_out = params.directions[static_cast<size_t>(params.out_dir[k])].data();
    double* dir_in = params.directions[static_cast<size_t>(params.in_dir[k])].data();
    problem.AddResidualBlock(new SegmentCost(&folded[k]), nullptr, params.joints[k].data(), dir_out,
                             &params.a[k], &params.c[k], dir_in, params.joints[k + 1].data());
    if (options.length_prior > 0) {
      problem.AddResidualBlock(new LengthPrior(start.a[k], options.length_prior), nullptr,
                               &params.a[k]);
      problem.AddResidualBlock(new LengthPrior(start.c[k], options.length_prior), nullptr,
                               &params.c[k]);
    }
    // Lengths between zero and the chord (or half as much again as they were): with aligned
    // tangents, longer ones would turn back on themselves.
    const double chord = (start.joints[k + 1] - start.joints[k]).norm();
    problem.SetParameterLowerBound(&params.a[k], 0, 0.0);
    problem.SetParameterLowerBound(&params.c[k], 0, 0.0);
    problem.SetParameterUpperBound(&params.a[k], 0, std::max(chord, 1.5 * start.a[k]));
    problem.SetParameterUpperBound(&params.c[k], 0, std::max(chord, 1.5 * start.c[k]));
  }
  for (Vec& d : params.directions) problem.SetManifold(d.data(), &sphere);
  // Corners (two directions) stay where the segmentation put them: free, a corner joint
  // could slide outwards, growing a hairpin that the samples beside it cannot see.
  for (size_t k = 1; k < count; ++k) {
    if (params.out_dir[k] != params.in_dir[k - 1])
      problem.SetParameterBlockConstant(params.joints[k].data());
  }

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options.max_solver_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;

  std::vector<double> distance = seg->distance_mm;
  std::vector<double> t = seg->t;
  // Samples of segment k: first_sample[k] up to first_sample[k + 1] (they are in order).
  std::vector<size_t> first_sample(count + 1, n);
  for (size_t i = n; i-- > 0;) first_sample[static_cast<size_t>(seg->segment_of[i])] = i;
  for (size_t k = count; k-- > 0;) first_sample[k] = std::min(first_sample[k], first_sample[k + 1]);
  report.cost_before = robust_cost(distance);
  for (int round = 0; round < options.rounds; ++round) {
    // Fold each segment's samples with their Huber weights at the current distances.
    for (FoldedSamples& f : folded) f = FoldedSamples{};
    std::vector<Eigen::Matrix4d> m(count, Eigen::Matrix4d::Zero());
    std::vector<Eigen::Matrix<double, 4, 3>> g(count, Eigen::Matrix<double, 4, 3>::Zero());
    for (size_t k = 0; k < count; ++k) folded[k].origin = params.joints[k];
    for (size_t i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(seg->segment_of[i]);
      double w = weight_of(i);
      if (delta > 0 && distance[i] > delta) w *= delta / distance[i];
      const double u = t[i];
      const Eigen::Vector4d beta = CubicBernstein(u);
      const Vec p = samples.row(static_cast<Eigen::Index>(i)).transpose() - folded[k].origin;
      m[k].noalias() += w * beta * beta.transpose();
      g[k].noalias() += w * beta * p.transpose();
    }
    for (size_t k = 0; k < count; ++k) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(m[k]);
      const Eigen::Vector4d lambda = eigen.eigenvalues();
      const double floor = 1e-12 * std::max(lambda.maxCoeff(), 1e-300);
      const Eigen::Matrix<double, 4, 3> vg = eigen.eigenvectors().transpose() * g[k];
      for (int r = 0; r < 4; ++r) {
        if (lambda[r] > floor) {
          const double root = std::sqrt(lambda[r]);
          folded[k].s.row(r) = root * eigen.eigenvectors().col(r).transpose();
          folded[k].h.row(r) = vg.row(r) / root;
        }
      }
    }
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    report.solver_iterations += static_cast<int>(summary.iterations.size());
    report.termination = ceres::TerminationTypeToString(summary.termination_type);
    report.solver_message = summary.message;
    // New closest points and distances on the refined path.
    internal::MeasureDistances(params.Segments(), samples, seg->segment_of, &t, &distance);
  }

  // Keep the tolerance: put violating segments back, with their joints and directions, and
  // check the neighbours that share them, until nothing violates. A segment whose control
  // polygon grew by a quarter (a loop the samples beside it cannot see) violates too.
  std::vector<char> reverted(count, 0);
  auto polygon = [](const Bezier3& b) {
    return (b.b[1] - b.b[0]).norm() + (b.b[2] - b.b[1]).norm() + (b.b[3] - b.b[2]).norm();
  };
  // The rule between samples: only where the refinement made an interval longer than the
  // segmentation had it (a two-sample segment whose handles could not be shortened enough
  // is left as it was).
  const std::vector<double> segmented_ratio = [&] {
    std::vector<PowerCubic> power(original.begin(), original.end());
    return internal::BetweenSampleRatios(power, original, samples, seg->segment_of, seg->t,
                                         tolerance_mm);
  }();
  for (;;) {
    std::vector<char> violates(count, 0);
    bool any = false;
    if (options.max_arc_ratio > 0 && n > 1) {
      const std::vector<Bezier3> now = params.Segments();
      std::vector<PowerCubic> power(now.begin(), now.end());
      const std::vector<double> ratio =
          internal::BetweenSampleRatios(power, now, samples, seg->segment_of, t, tolerance_mm);
      for (size_t i = 0; i + 1 < n; ++i) {
        if (ratio[i] <= std::max(options.max_arc_ratio, segmented_ratio[i])) continue;
        for (size_t k : {static_cast<size_t>(seg->segment_of[i]),
                         static_cast<size_t>(seg->segment_of[i + 1])}) {
          if (!reverted[k] && !violates[k]) {
            violates[k] = 1, any = true;
            ++report.loop_reverted_segments;
          }
        }
      }
    }
    for (size_t k = 0; k < count; ++k) {
      if (!reverted[k] && polygon(params.Segment(k)) > 1.25 * polygon(original[k]) + tolerance_mm) {
        violates[k] = 1, any = true;
      }
    }
    for (size_t i = 0; i < n; ++i) {
      if (distance[i] > tolerance_mm) {
        const size_t k = static_cast<size_t>(seg->segment_of[i]);
        if (!reverted[k]) violates[k] = 1, any = true;
      }
    }
    if (!any) break;
    for (size_t k = 0; k < count; ++k) {
      if (!violates[k]) continue;
      reverted[k] = 1;
      ++report.reverted_segments;
      params.joints[k] = start.joints[k];
      params.joints[k + 1] = start.joints[k + 1];
      params.directions[static_cast<size_t>(params.out_dir[k])] =
          start.directions[static_cast<size_t>(start.out_dir[k])];
      params.directions[static_cast<size_t>(params.in_dir[k])] =
          start.directions[static_cast<size_t>(start.in_dir[k])];
      params.a[k] = start.a[k];
      params.c[k] = start.c[k];
      for (size_t i = first_sample[k]; i < first_sample[k + 1]; ++i) t[i] = seg->t[i];
    }
    internal::MeasureDistances(params.Segments(), samples, seg->segment_of, &t, &distance);
    // Every segment reverted gives back the segmentation, which meets the tolerance.
    if (std::all_of(reverted.begin(), reverted.end(), [](char r) { return r != 0; })) break;
  }
  report.cost_after = robust_cost(distance);
  seg->path = PiecewiseBezier3(params.Segments());
  seg->t = std::move(t);
  seg->distance_mm = std::move(distance);
  seg->max_error_mm = *std::max_element(seg->distance_mm.begin(), seg->distance_mm.end());
  if (n > 1) {
    const std::vector<Bezier3>& now = seg->path.segments();
    std::vector<PowerCubic> power(now.begin(), now.end());
    const std::vector<double> ratio =
        internal::BetweenSampleRatios(power, now, samples, seg->segment_of, seg->t, tolerance_mm);
    seg->max_arc_ratio = *std::max_element(ratio.begin(), ratio.end());
  }
  return report;
}

}  // namespace mocap
