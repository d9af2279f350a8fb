// A piecewise cubic Bézier curve: segment i covers the knot interval [knots[i], knots[i+1]]
// and is evaluated at the local parameter (x - knots[i]) / (knots[i+1] - knots[i]).
// For the motion path Q the knots are the integers 0..n (x is the spline parameter u); for the
// motion graph S they are times in seconds. Continuity between segments is whatever the
// control points give; the curve does not enforce it.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "mocap/check.h"
#include "mocap/curve/bezier.h"
#include "mocap/status.h"

namespace mocap {

template <typename P>
class PiecewiseBezier {
 public:
  using Segment = CubicBezier<P>;

  PiecewiseBezier() = default;

  // Segments on the integer knots 0, 1, ..., segments.size().
  explicit PiecewiseBezier(std::vector<Segment> segments) : segments_(std::move(segments)) {
    knots_.resize(segments_.size() + 1);
    for (size_t i = 0; i < knots_.size(); ++i) knots_[i] = static_cast<double>(i);
  }

  // Segments on the given knots, which must be finite, strictly increasing and one more than
  // the segments; checked (a broken precondition stops the program, see Create()).
  PiecewiseBezier(std::vector<double> knots, std::vector<Segment> segments)
      : knots_(std::move(knots)), segments_(std::move(segments)) {
    const Status s = Validate(knots_, segments_.size());
    MOCAP_CHECK(s.ok(), s.message().c_str());
  }

  // As the constructor, but returns an error for knots that are not valid.
  static Result<PiecewiseBezier> Create(std::vector<double> knots, std::vector<Segment> segments) {
    Status s = Validate(knots, segments.size());
    if (!s.ok()) return s;
    PiecewiseBezier c;
    c.knots_ = std::move(knots);
    c.segments_ = std::move(segments);
    return c;
  }

  static Status Validate(const std::vector<double>& knots, size_t segment_count) {
    if (segment_count == 0)
      return {ErrorCode::kInvalidArgument, "a curve needs at least one segment"};
    if (knots.size() != segment_count + 1) {
      return {ErrorCode::kInvalidArgument, "expected " + std::to_string(segment_count + 1) +
                                               " knots for " + std::to_string(segment_count) +
                                               " segments, got " + std::to_string(knots.size())};
    }
    for (size_t i = 0; i < knots.size(); ++i) {
      if (!std::isfinite(knots[i]))
        return {ErrorCode::kInvalidArgument, "knot " + std::to_string(i) + " is not finite"};
      if (i > 0 && !(knots[i] > knots[i - 1]))
        return {ErrorCode::kInvalidArgument, "knots must increase strictly, but knot " +
                                                 std::to_string(i) + " is not above knot " +
                                                 std::to_string(i - 1)};
    }
    return Status::Ok();
  }

  bool empty() const { return segments_.empty(); }
  int SegmentCount() const { return static_cast<int>(segments_.size()); }
  const std::vector<double>& knots() const { return knots_; }
  const std::vector<Segment>& segments() const { return segments_; }
  const Segment& segment(int i) const { return segments_[static_cast<size_t>(i)]; }
  Segment& mutable_segment(int i) { return segments_[static_cast<size_t>(i)]; }
  double StartKnot() const { return knots_.front(); }
  double EndKnot() const { return knots_.back(); }

  // The segment i with knots[i] <= x < knots[i+1]; 0 before the domain, the last segment at
  // and after its end. O(log n).
  int Locate(double x) const {
    if (segments_.size() <= 1) return 0;
    const auto first = knots_.begin() + 1, last = knots_.end() - 1;
    return static_cast<int>(std::upper_bound(first, last, x) - first);
  }

  // As Locate(x), but O(1) when x lies in segment `hint` or the next one (sequential access).
  int Locate(double x, int hint) const {
    const int n = SegmentCount();
    if (hint >= 0 && hint < n) {
      const size_t h = static_cast<size_t>(hint);
      if (x >= knots_[h]) {
        if (x < knots_[h + 1] || hint == n - 1) return hint;
        if (hint + 1 == n - 1 || x < knots_[h + 2]) return hint + 1;
      } else if (hint == 0) {
        return 0;
      }
    }
    return Locate(x);
  }

  // (x - knots[i]) / (knots[i+1] - knots[i]); not clamped.
  double LocalParameter(int i, double x) const {
    const size_t k = static_cast<size_t>(i);
    return (x - knots_[k]) / (knots_[k + 1] - knots_[k]);
  }
  double SegmentWidth(int i) const {
    return knots_[static_cast<size_t>(i) + 1] - knots_[static_cast<size_t>(i)];
  }

  // The curve at x, clamped to [StartKnot(), EndKnot()].
  P Evaluate(double x) const {
    const int i = Locate(x);
    return segment(i).Evaluate(std::clamp(LocalParameter(i, x), 0.0, 1.0));
  }
  // First and second derivatives with respect to x (not to the local parameter).
  P Derivative(double x) const {
    const int i = Locate(x);
    return P(segment(i).Derivative(std::clamp(LocalParameter(i, x), 0.0, 1.0)) / SegmentWidth(i));
  }
  P SecondDerivative(double x) const {
    const int i = Locate(x);
    const double h = SegmentWidth(i);
    return P(segment(i).SecondDerivative(std::clamp(LocalParameter(i, x), 0.0, 1.0)) / (h * h));
  }

  // The same curve with the extra knots inserted by de Casteljau subdivision; knots that are
  // outside the open domain or already present are ignored. The shape does not change
  // (the paper's section 7, property 2).
  PiecewiseBezier Refined(std::vector<double> extra) const {
    std::sort(extra.begin(), extra.end());
    PiecewiseBezier out;
    out.knots_.reserve(knots_.size() + extra.size());
    out.segments_.reserve(segments_.size() + extra.size());
    size_t e = 0;
    for (size_t i = 0; i < segments_.size(); ++i) {
      const double k0 = knots_[i], k1 = knots_[i + 1];
      while (e < extra.size() && extra[e] <= k0) ++e;
      out.knots_.push_back(k0);
      double t_prev = 0.0;
      for (; e < extra.size() && extra[e] < k1; ++e) {
        if (!out.knots_.empty() && extra[e] <= out.knots_.back()) continue;  // duplicate
        const double t = (extra[e] - k0) / (k1 - k0);
        out.segments_.push_back(segments_[i].Restrict(t_prev, t));
        out.knots_.push_back(extra[e]);
        t_prev = t;
      }
      out.segments_.push_back(t_prev > 0.0 ? segments_[i].Restrict(t_prev, 1.0) : segments_[i]);
    }
    out.knots_.push_back(knots_.back());
    return out;
  }

  // The largest jump of value and of first derivative (with respect to x) at interior knots:
  // zero for a C1 curve up to rounding.
  std::pair<double, double> ContinuityJumps() const {
    double value_jump = 0.0, slope_jump = 0.0;
    for (int i = 0; i + 1 < SegmentCount(); ++i) {
      const Segment& a = segment(i);
      const Segment& b = segment(i + 1);
      value_jump = std::max(value_jump, Norm(P(b.b[0] - a.b[3])));
      const P da = P(a.Derivative(1.0) / SegmentWidth(i));
      const P db = P(b.Derivative(0.0) / SegmentWidth(i + 1));
      slope_jump = std::max(slope_jump, Norm(P(db - da)));
    }
    return {value_jump, slope_jump};
  }

 private:
  static double Norm(const double& v) { return std::abs(v); }
  template <typename V>
  static double Norm(const V& v) {
    return v.norm();
  }

  std::vector<double> knots_;
  std::vector<Segment> segments_;
};

using PiecewiseBezier1 = PiecewiseBezier<double>;
using PiecewiseBezier3 = PiecewiseBezier<Eigen::Vector3d>;

// a + b, exactly: both are refined to the union of their knots, then their control points are
// added segment by segment (the paper's section 7). The domains must be the same. A knot of
// b within a part in 10^12 of the domain from one of a's is moved onto it first (knots
// computed two ways differ by rounding, and would otherwise leave slivers of segments).
template <typename P>
Result<PiecewiseBezier<P>> Add(const PiecewiseBezier<P>& a, const PiecewiseBezier<P>& b_in) {
  if (a.empty() || b_in.empty())
    return Status(ErrorCode::kInvalidArgument, "cannot add an empty curve");
  if (a.StartKnot() != b_in.StartKnot() || a.EndKnot() != b_in.EndKnot()) {
    return Status(ErrorCode::kInvalidArgument, "curves to add must share their domain");
  }
  const double eps = 1e-12 * (a.EndKnot() - a.StartKnot());
  std::vector<double> snapped = b_in.knots();
  for (size_t i = 1; i + 1 < snapped.size(); ++i) {
    const auto it = std::lower_bound(a.knots().begin(), a.knots().end(), snapped[i] - eps);
    if (it != a.knots().end() && std::abs(*it - snapped[i]) <= eps && *it > snapped[i - 1] &&
        *it < snapped[i + 1]) {
      snapped[i] = *it;
    }
  }
  const PiecewiseBezier<P> b(std::move(snapped), b_in.segments());
  const PiecewiseBezier<P> ra = a.Refined(b.knots());
  const PiecewiseBezier<P> rb = b.Refined(a.knots());
  if (ra.knots() != rb.knots()) {
    return Status(ErrorCode::kInconsistent,
                  "refined knot vectors differ (knots too close together)");
  }
  std::vector<CubicBezier<P>> sum(ra.segments().size());
  for (size_t i = 0; i < sum.size(); ++i) sum[i] = ra.segments()[i] + rb.segments()[i];
  return PiecewiseBezier<P>(ra.knots(), std::move(sum));
}

}  // namespace mocap
