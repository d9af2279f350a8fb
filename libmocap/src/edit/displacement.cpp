#include "mocap/edit/displacement.h"

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace mocap {
namespace {

// F^(order) at knot `knot` equals `value`.
struct Condition {
  int knot;
  int order;
  double value;
};

// Coefficients of F^(order) at the start (end = false) or end of a segment of width h, on
// its four control values.
Eigen::Vector4d DerivativeRow(int order, bool end, double h) {
  switch (order) {
    case 0: return end ? Eigen::Vector4d(0, 0, 0, 1) : Eigen::Vector4d(1, 0, 0, 0);
    case 1: return (end ? Eigen::Vector4d(0, 0, -3, 3) : Eigen::Vector4d(-3, 3, 0, 0)) / h;
    default: return (end ? Eigen::Vector4d(0, 6, -12, 6) : Eigen::Vector4d(6, -12, 6, 0)) / (h * h);
  }
}

// The piecewise cubic on `knots` with continuity C^c at the interior knots that meets the
// conditions and has the least integral of F''^2: a small equality-constrained quadratic
// program, solved through its KKT system.
Result<PiecewiseBezier1> Smoothest(const std::vector<double>& knots, int c, const std::vector<Condition>& conditions) {
  const int segments = static_cast<int>(knots.size()) - 1;
  const int n = 4 * segments;
  auto width = [&](int k) { return knots[static_cast<size_t>(k) + 1] - knots[static_cast<size_t>(k)]; };
  // Energy: on a segment of width h, F'' = 6/h^2 (d0 (1 - u) + d1 u) with
  // d0 = c0 - 2 c1 + c2, d1 = c1 - 2 c2 + c3, so the integral is 12/h^3 (d0^2 + d0 d1 + d1^2).
  Eigen::MatrixXd energy = Eigen::MatrixXd::Zero(n, n);
  const Eigen::Vector4d a(1, -2, 1, 0), b(0, 1, -2, 1);
  const Eigen::Matrix4d block = a * a.transpose() + 0.5 * (a * b.transpose() + b * a.transpose()) + b * b.transpose();
  for (int k = 0; k < segments; ++k) energy.block<4, 4>(4 * k, 4 * k) = 12.0 / std::pow(width(k), 3) * block;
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
  kkt.topLeftCorner(n, n) = 2.0 * energy;
  for (int i = 0; i < m; ++i) {
    kkt.block(n + i, 0, 1, n) = rows[static_cast<size_t>(i)];
    kkt.block(0, n + i, n, 1) = rows[static_cast<size_t>(i)].transpose();
    right[n + i] = rhs[static_cast<size_t>(i)];
  }
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> solver(kkt);
  Eigen::VectorXd x = solver.solve(right);
  x += solver.solve(right - kkt * x);  // one step of iterative refinement
  for (int i = 0; i < m; ++i) {
    const double residual = rows[static_cast<size_t>(i)].dot(x.head(n)) - rhs[static_cast<size_t>(i)];
    if (!(std::abs(residual) <= 1e-9 * (1.0 + std::abs(rhs[static_cast<size_t>(i)])))) {
      return Status(ErrorCode::kInvalidArgument, "the displacement function's conditions contradict each other");
    }
  }
  std::vector<Bezier1> pieces(static_cast<size_t>(segments));
  for (int k = 0; k < segments; ++k) pieces[static_cast<size_t>(k)] = Bezier1{{x[4 * k], x[4 * k + 1], x[4 * k + 2], x[4 * k + 3]}};
  // Values at knots are control values: make them exact (continuous, and as required).
  for (int k = 0; k + 1 < segments; ++k) pieces[static_cast<size_t>(k) + 1].b[0] = pieces[static_cast<size_t>(k)].b[3];
  for (const Condition& cond : conditions) {
    if (cond.order != 0) continue;
    if (cond.knot > 0) pieces[static_cast<size_t>(cond.knot) - 1].b[3] = cond.value;
    if (cond.knot < segments) pieces[static_cast<size_t>(cond.knot)].b[0] = cond.value;
  }
  return PiecewiseBezier1::Create(knots, std::move(pieces));
}

// Knots splitting [a, b] into four equal segments, without a (the caller has it).
void AddQuarters(double a, double b, std::vector<double>* knots) {
  for (int i = 1; i <= 4; ++i) knots->push_back(i == 4 ? b : a + (b - a) * i / 4.0);
}

Status CheckUnit(double v, const char* name) {
  if (!(v >= 0.0 && v <= 1.0)) return Status(ErrorCode::kInvalidArgument, std::string(name) + " must lie in [0, 1], got " + std::to_string(v));
  return Status::Ok();
}

}  // namespace

Result<PiecewiseBezier1> PositionalDisplacement(double x, const DisplacementShape& shape, Continuity continuity) {
  if (!(x > 0.0 && x < 1.0)) return Status(ErrorCode::kInvalidArgument, "the edited time must lie inside the range (x in (0, 1)), got x = " + std::to_string(x));
  for (const auto& [v, name] : {std::pair{shape.k, "shape k"}, {shape.b1, "shape b1"}, {shape.b2, "shape b2"}}) {
    if (Status s = CheckUnit(v, name); !s.ok()) return s;
  }
  const int c = continuity == Continuity::kC2 ? 2 : 1;
  const double p0 = x - 0.5 * shape.k * x, p1 = x + 0.5 * shape.k * (1.0 - x);
  std::vector<double> knots = {0.0};
  AddQuarters(0.0, p0, &knots);
  const int left_end = 4;
  if (p1 > p0) knots.push_back(p1);
  const int right_start = static_cast<int>(knots.size()) - 1;
  AddQuarters(p1, 1.0, &knots);
  const int last = static_cast<int>(knots.size()) - 1;
  std::vector<Condition> conditions;
  for (int knot : {0, last}) {
    for (int order = 0; order <= c; ++order) conditions.push_back({knot, order, 0.0});
  }
  for (int knot : {left_end, right_start}) {
    conditions.push_back({knot, 0, 1.0});
    for (int order = 1; order <= c; ++order) conditions.push_back({knot, order, 0.0});
  }
  conditions.push_back({2, 0, shape.b1});
  conditions.push_back({right_start + 2, 0, shape.b2});
  Result<PiecewiseBezier1> f = Smoothest(knots, c, conditions);
  if (!f.ok()) return f;
  // Refuse shapes that overshoot: F must stay within [0, 1].
  for (const Bezier1& seg : f->segments()) {
    for (int i = 0; i <= 32; ++i) {
      const double v = seg.Evaluate(i / 32.0);
      if (v > 1.0 + 1e-9 || v < -1e-9) {
        return Status(ErrorCode::kInvalidArgument,
                      "shape (k " + std::to_string(shape.k) + ", b1 " + std::to_string(shape.b1) + ", b2 " +
                          std::to_string(shape.b2) + ") makes the displacement leave [0, 1]; use b1 and b2 nearer 0.5");
      }
    }
  }
  return f;
}

Result<PiecewiseBezier1> VelocityDisplacement(double x, Continuity continuity) {
  if (!(x > 0.0 && x < 1.0)) return Status(ErrorCode::kInvalidArgument, "the edited time must lie inside the range (x in (0, 1)), got x = " + std::to_string(x));
  const int c = continuity == Continuity::kC2 ? 2 : 1;
  std::vector<double> knots = {0.0};
  AddQuarters(0.0, x, &knots);
  AddQuarters(x, 1.0, &knots);
  std::vector<Condition> conditions = {{4, 0, 0.0}, {4, 1, 1.0}};
  for (int knot : {0, 8}) {
    for (int order = 0; order <= c; ++order) conditions.push_back({knot, order, 0.0});
  }
  return Smoothest(knots, c, conditions);
}

Result<PiecewiseBezier1> EndCorrection(double d0, double d1, double e0, double e1, double k, Continuity continuity) {
  if (!(k > 0.0 && k <= 0.5)) return Status(ErrorCode::kInvalidArgument, "the correction's range of influence k must lie in (0, 0.5], got " + std::to_string(k));
  const int c = continuity == Continuity::kC2 ? 2 : 1;
  // Four segments for each end's correction (enough freedom for C2), one zero segment
  // between them unless they meet.
  std::vector<double> knots = {0.0};
  AddQuarters(0.0, k, &knots);
  const int left_end = 4;
  if (k < 0.5) knots.push_back(1.0 - k);
  const int right_start = static_cast<int>(knots.size()) - 1;
  AddQuarters(1.0 - k, 1.0, &knots);
  const int last = static_cast<int>(knots.size()) - 1;
  std::vector<Condition> conditions = {{0, 0, 0.0}, {0, 1, d0}, {last, 0, 0.0}, {last, 1, d1}};
  if (c == 2) conditions.push_back({0, 2, e0}), conditions.push_back({last, 2, e1});
  for (int knot : {left_end, right_start}) {
    conditions.push_back({knot, 0, 0.0});
    if (k < 0.5) {
      for (int order = 1; order <= c; ++order) conditions.push_back({knot, order, 0.0});
    }
  }
  return Smoothest(knots, c, conditions);
}

}  // namespace mocap
