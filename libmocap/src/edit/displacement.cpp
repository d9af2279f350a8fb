#include "mocap/edit/displacement.h"

#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "edit/smoothest.h"
#include "internal/number_text.h"

namespace mocap {
namespace {

using internal::Condition;
using internal::Smoothest;

// Knots splitting [a, b] into four equal segments, without a (the caller has it).
void AddQuarters(double a, double b, std::vector<double>* knots) {
  for (int i = 1; i <= 4; ++i) knots->push_back(i == 4 ? b : a + (b - a) * i / 4.0);
}

Status CheckUnit(double v, const char* name) {
  if (!(v >= 0.0 && v <= 1.0))
    return Status(ErrorCode::kInvalidArgument,
                  std::string(name) + " must lie in [0, 1], got " + internal::NumberText(v));
  return Status::Ok();
}

}  // namespace

Result<PiecewiseBezier1> PositionalDisplacement(double x, const DisplacementShape& shape,
                                                Continuity continuity) {
  if (!(x > 0.0 && x < 1.0))
    return Status(ErrorCode::kInvalidArgument,
                  "the edited time must lie inside the range (x in (0, 1)), got x = " +
                      internal::NumberText(x));
  for (const auto& [v, name] :
       {std::pair{shape.k, "shape k"}, {shape.b1, "shape b1"}, {shape.b2, "shape b2"}}) {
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
                      "shape (k " + std::to_string(shape.k) + ", b1 " +
                          internal::NumberText(shape.b1) + ", b2 " +
                          internal::NumberText(shape.b2) +
                          ") makes the displacement leave [0, 1]; use b1 and b2 nearer 0.5");
      }
    }
  }
  return f;
}

Result<PiecewiseBezier1> VelocityDisplacement(double x, Continuity continuity) {
  if (!(x > 0.0 && x < 1.0))
    return Status(ErrorCode::kInvalidArgument,
                  "the edited time must lie inside the range (x in (0, 1)), got x = " +
                      internal::NumberText(x));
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

Result<PiecewiseBezier1> EndCorrection(double d0, double d1, double e0, double e1, double k,
                                       Continuity continuity) {
  if (!(k > 0.0 && k <= 0.5))
    return Status(
        ErrorCode::kInvalidArgument,
        "the correction's range of influence k must lie in (0, 0.5], got " + std::to_string(k));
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
