// Cutting a piecewise Bézier into the parts before, inside and after a range, joining parts
// again, and adding a curve over a part of another's domain: the edits change a range of a
// long curve at a cost that does not grow with the rest of it.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "mocap/curve/piecewise_bezier.h"

namespace mocap::internal {

template <typename P>
struct CurvePart {
  std::vector<double> knots;  // one more than the segments; empty for no part
  std::vector<CubicBezier<P>> segments;
};

// c cut at a and b (knots inserted there, a < b inside c's domain). A cut within a part in
// 10^12 of the domain from a knot is made at the knot (the two were computed two ways).
// Fails, cutting nothing, when a and b are not an ordered pair inside the domain, or come
// so close that they are cut at one knot (nothing would be inside).
template <typename P>
Status Cut(const PiecewiseBezier<P>& c, double a, double b, CurvePart<P>* before,
           CurvePart<P>* inside, CurvePart<P>* after) {
  const double eps = 1e-12 * (c.EndKnot() - c.StartKnot());
  auto snap = [&](double x) {
    const auto it = std::lower_bound(c.knots().begin(), c.knots().end(), x - eps);
    return it != c.knots().end() && std::abs(*it - x) <= eps ? *it : x;
  };
  a = snap(a);
  b = snap(b);
  if (!(a < b) || !(a >= c.StartKnot()) || !(b <= c.EndKnot())) {
    return Status(ErrorCode::kInvalidArgument,
                  "the range to cut is empty at the curve's resolution (its ends are within "
                  "10^-12 of the curve's domain of each other) or leaves the curve");
  }
  const int first = c.Locate(a), last = c.Locate(b);
  // Only the segments holding a and b are split: refine a copy of that stretch.
  std::vector<double> knots(c.knots().begin() + first, c.knots().begin() + last + 2);
  std::vector<CubicBezier<P>> segments(c.segments().begin() + first,
                                       c.segments().begin() + last + 1);
  const PiecewiseBezier<P> stretch =
      PiecewiseBezier<P>(std::move(knots), std::move(segments)).Refined({a, b});
  auto put = [](CurvePart<P>* p, double k0, double k1, const CubicBezier<P>& s) {
    if (p->knots.empty()) p->knots.push_back(k0);
    p->knots.push_back(k1);
    p->segments.push_back(s);
  };
  for (int i = 0; i < first; ++i)
    put(before, c.knots()[static_cast<size_t>(i)], c.knots()[static_cast<size_t>(i) + 1],
        c.segment(i));
  for (int i = 0; i < stretch.SegmentCount(); ++i) {
    const double k0 = stretch.knots()[static_cast<size_t>(i)],
                 k1 = stretch.knots()[static_cast<size_t>(i) + 1];
    put(k1 <= a ? before : (k0 >= b ? after : inside), k0, k1, stretch.segment(i));
  }
  for (int i = last + 1; i < c.SegmentCount(); ++i)
    put(after, c.knots()[static_cast<size_t>(i)], c.knots()[static_cast<size_t>(i) + 1],
        c.segment(i));
  if (inside->segments.empty())
    return Status(ErrorCode::kInvalidArgument, "the range to cut holds no part of the curve");
  return Status::Ok();
}

// The parts one after the other (each starting where the one before ends).
template <typename P>
Result<PiecewiseBezier<P>> Join(const std::vector<const CurvePart<P>*>& parts) {
  std::vector<double> knots;
  std::vector<CubicBezier<P>> segments;
  for (const CurvePart<P>* p : parts) {
    if (p->segments.empty()) continue;
    knots.insert(knots.end(), p->knots.begin() + (knots.empty() ? 0 : 1), p->knots.end());
    segments.insert(segments.end(), p->segments.begin(), p->segments.end());
  }
  return PiecewiseBezier<P>::Create(std::move(knots), std::move(segments));
}

// c + d, where d's domain is a part of c's (d is taken as zero elsewhere): exact, as Add.
template <typename P>
Result<PiecewiseBezier<P>> AddOver(const PiecewiseBezier<P>& c, const PiecewiseBezier<P>& d) {
  if (d.StartKnot() < c.StartKnot() || d.EndKnot() > c.EndKnot()) {
    return Status(ErrorCode::kInvalidArgument,
                  "the curve to add reaches beyond the other's domain");
  }
  CurvePart<P> before, inside, after;
  if (Status s = Cut(c, d.StartKnot(), d.EndKnot(), &before, &inside, &after); !s.ok()) return s;
  // d on exactly the cut's domain (its ends may have been snapped to c's knots).
  std::vector<double> knots = d.knots();
  knots.front() = inside.knots.front();
  knots.back() = inside.knots.back();
  const Result<PiecewiseBezier<P>> moved =
      PiecewiseBezier<P>::Create(std::move(knots), d.segments());
  if (!moved.ok()) return moved.status();
  Result<PiecewiseBezier<P>> part = PiecewiseBezier<P>::Create(inside.knots, inside.segments);
  if (!part.ok()) return part.status();
  Result<PiecewiseBezier<P>> sum = Add(*part, *moved);
  if (!sum.ok()) return sum.status();
  const CurvePart<P> middle{sum->knots(), sum->segments()};
  return Join<P>({&before, &middle, &after});
}

// The cubic Hermite through values v (made non-decreasing) at knots t with slopes d,
// slopes lowered where needed (never raised) so that every segment's control values are in
// order and the curve never decreases.
inline CurvePart<double> MonotoneHermite(const std::vector<double>& t, std::vector<double> v,
                                         std::vector<double> d) {
  const size_t n = t.size();
  for (size_t i = 1; i < n; ++i) v[i] = std::max(v[i], v[i - 1]);
  for (size_t i = 0; i + 1 < n; ++i) {
    const double delta = (v[i + 1] - v[i]) / (t[i + 1] - t[i]);
    d[i] = std::max(d[i], 0.0);
    d[i + 1] = std::max(d[i + 1], 0.0);
    if (d[i] + d[i + 1] > 3.0 * delta) {
      const double scale = d[i] + d[i + 1] > 0 ? 3.0 * delta / (d[i] + d[i + 1]) : 0.0;
      d[i] *= scale;
      d[i + 1] *= scale;
    }
  }
  CurvePart<double> part;
  part.knots = t;
  for (size_t i = 0; i + 1 < n; ++i) {
    const double h = t[i + 1] - t[i];
    part.segments.push_back(
        Bezier1{{v[i], v[i] + d[i] * h / 3.0, v[i + 1] - d[i + 1] * h / 3.0, v[i + 1]}});
  }
  return part;
}

}  // namespace mocap::internal
