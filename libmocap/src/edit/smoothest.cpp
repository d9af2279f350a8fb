#include "edit/smoothest.h"

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "internal/number_text.h"

namespace mocap::internal {
namespace {

// Coefficients of F^(order) at the start (end = false) or end of a segment of width h, on
// its four control values.
Eigen::Vector4d DerivativeRow(int order, bool end, double h) {
  switch (order) {
    case 0:
      return end ? Eigen::Vector4d(0, 0, 0, 1) : Eigen::Vector4d(1, 0, 0, 0);
    case 1:
      return (end ? Eigen::Vector4d(0, 0, -3, 3) : Eigen::Vector4d(-3, 3, 0, 0)) / h;
    default:
      return (end ? Eigen::Vector4d(0, 6, -12, 6) : Eigen::Vector4d(6, -12, 6, 0)) / (h * h);
  }
}

}  // namespace

Result<PiecewiseBezier1> Smoothest(const std::vector<double>& knots, int c,
                                   const std::vector<Condition>& conditions) {
  const int segments = static_cast<int>(knots.size()) - 1;
  const int n = 4 * segments;
  auto width = [&](int k) {
    return knots[static_cast<size_t>(k) + 1] - knots[static_cast<size_t>(k)];
  };
  // Energy: on a segment of width h, F'' = 6/h^2 (d0 (1 - u) + d1 u) with
  // d0 = c0 - 2 c1 + c2, d1 = c1 - 2 c2 + c3, so the integral is 12/h^3 (d0^2 + d0 d1 + d1^2).
  Eigen::MatrixXd energy = Eigen::MatrixXd::Zero(n, n);
  const Eigen::Vector4d a(1, -2, 1, 0), b(0, 1, -2, 1);
  const Eigen::Matrix4d block =
      a * a.transpose() + 0.5 * (a * b.transpose() + b * a.transpose()) + b * b.transpose();
  for (int k = 0; k < segments; ++k)
    energy.block<4, 4>(4 * k, 4 * k) = 12.0 / std::pow(width(k), 3) * block;
  // Constraints: continuity, then the conditions.
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> rhs;
  for (int k = 0; k + 1 < segments; ++k) {
    for (int order = 0; order <= c; ++order) {
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
      row.segment<4>(4 * k) = DerivativeRow(order, true, width(k)).transpose();
      row.segment<4>(4 * (k + 1)) -= DerivativeRow(order, false, width(k + 1)).transpose();
      rows.push_back(row);
      rhs.push_back(0.0);
    }
  }
  for (const Condition& cond : conditions) {
    const bool end = cond.knot == segments;
    const int k = end ? segments - 1 : cond.knot;
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
    row.segment<4>(4 * k) = DerivativeRow(cond.order, end, width(k)).transpose();
    rows.push_back(row);
    rhs.push_back(cond.value);
  }
  const int m = static_cast<int>(rows.size());
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + m, n + m);
  Eigen::VectorXd right = Eigen::VectorXd::Zero(n + m);
  // The minimiser does not depend on the energy's scale: bring it to the constraints' size
  // so that the KKT system is well balanced.
  kkt.topLeftCorner(n, n) = (2.0 / std::max(energy.cwiseAbs().maxCoeff(), 1e-300)) * energy;
  for (int i = 0; i < m; ++i) {
    kkt.block(n + i, 0, 1, n) = rows[static_cast<size_t>(i)];
    kkt.block(0, n + i, n, 1) = rows[static_cast<size_t>(i)].transpose();
    right[n + i] = rhs[static_cast<size_t>(i)];
  }
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> solver(kkt);
  Eigen::VectorXd x = solver.solve(right);
  for (int step = 0; step < 2; ++step) x += solver.solve(right - kkt * x);  // iterative refinement
  for (int i = 0; i < m; ++i) {
    const double residual =
        rows[static_cast<size_t>(i)].dot(x.head(n)) - rhs[static_cast<size_t>(i)];
    const double scale = rows[static_cast<size_t>(i)].cwiseAbs().dot(x.head(n).cwiseAbs()) +
                         std::abs(rhs[static_cast<size_t>(i)]);
    if (!(std::abs(residual) <= 1e-9 * (1.0 + scale))) {
      return Status(ErrorCode::kInvalidArgument,
                    "the displacement function's conditions contradict each other (row " +
                        std::to_string(i) + " of " + std::to_string(m) + ", residual " +
                        internal::NumberText(residual) + ", scale " + internal::NumberText(scale) +
                        ")");
    }
  }
  std::vector<Bezier1> pieces(static_cast<size_t>(segments));
  for (int k = 0; k < segments; ++k)
    pieces[static_cast<size_t>(k)] = Bezier1{{x[4 * k], x[4 * k + 1], x[4 * k + 2], x[4 * k + 3]}};
  // Values at knots are control values: make them exact (continuous, and as required).
  for (int k = 0; k + 1 < segments; ++k)
    pieces[static_cast<size_t>(k) + 1].b[0] = pieces[static_cast<size_t>(k)].b[3];
  for (const Condition& cond : conditions) {
    if (cond.order != 0) continue;
    if (cond.knot > 0) pieces[static_cast<size_t>(cond.knot) - 1].b[3] = cond.value;
    if (cond.knot < segments) pieces[static_cast<size_t>(cond.knot)].b[0] = cond.value;
  }
  return PiecewiseBezier1::Create(knots, std::move(pieces));
}

}  // namespace mocap::internal
