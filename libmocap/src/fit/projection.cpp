#include "fit/projection.h"

#include <algorithm>
#include <cmath>

namespace mocap::internal {

double Project(const PowerCubic& b, const Eigen::Vector3d& p, double u, double* distance2) {
  Eigen::Vector3d q = b.Evaluate(u);
  double best = (q - p).squaredNorm();
  for (int iter = 0; iter < 8; ++iter) {
    // The Newton step of NewtonStep, reusing the point already evaluated at u.
    const Eigen::Vector3d d = q - p;
    const Eigen::Vector3d d1 = b.c1 + u * (2.0 * b.c2 + 3.0 * u * b.c3);
    const Eigen::Vector3d d2 = 2.0 * b.c2 + 6.0 * u * b.c3;
    const double num = d.dot(d1), den = d1.dot(d1) + d.dot(d2);
    if (!(std::abs(den) > 0)) break;
    const double next = std::clamp(u - num / den, 0.0, 1.0);
    const Eigen::Vector3d qn = b.Evaluate(next);
    const double dn = (qn - p).squaredNorm();
    if (!(dn < best)) break;
    const bool converged = std::abs(next - u) < 1e-9;
    best = dn;
    u = next;
    q = qn;
    if (converged) break;  // Newton's next step would move by ~1e-18
  }
  if (distance2 != nullptr) *distance2 = best;
  return u;
}

double BoxDistance2(const Bezier3& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d lo = b.b[0].cwiseMin(b.b[1]).cwiseMin(b.b[2]).cwiseMin(b.b[3]);
  const Eigen::Vector3d hi = b.b[0].cwiseMax(b.b[1]).cwiseMax(b.b[2]).cwiseMax(b.b[3]);
  return (p.cwiseMax(lo).cwiseMin(hi) - p).squaredNorm();
}

double MeasureDistances(const std::vector<Bezier3>& segments, const Eigen::MatrixX3d& samples,
                        const std::vector<int>& segment_of, std::vector<double>* t,
                        std::vector<double>* distance) {
  const int count = static_cast<int>(segments.size());
  std::vector<PowerCubic> power;
  power.reserve(segments.size());
  for (const Bezier3& b : segments) power.emplace_back(b);
  distance->resize(segment_of.size());
  double max = 0.0;
  for (size_t i = 0; i < segment_of.size(); ++i) {
    const int k = segment_of[i];
    const PowerCubic& own = power[static_cast<size_t>(k)];
    const Eigen::Vector3d p = samples.row(static_cast<Eigen::Index>(i)).transpose();
    double best = 0.0;
    (*t)[i] = Project(own, p, (*t)[i], &best);
    // A neighbour can only be closer if its box is; start from the end it shares with this
    // segment, and from its middle.
    for (int other : {k - 1, k + 1}) {
      if (other < 0 || other >= count) continue;
      if (BoxDistance2(segments[static_cast<size_t>(other)], p) >= best) continue;
      const PowerCubic& b = power[static_cast<size_t>(other)];
      for (double start : {other < k ? 1.0 : 0.0, 0.5}) {
        double d2 = 0.0;
        Project(b, p, start, &d2);
        best = std::min(best, d2);
      }
    }
    (*distance)[i] = std::sqrt(best);
    max = std::max(max, (*distance)[i]);
  }
  return max;
}

std::vector<double> BetweenSampleRatios(const std::vector<PowerCubic>& power,
                                        const std::vector<Bezier3>& segments,
                                        const Eigen::MatrixX3d& samples,
                                        const std::vector<int>& segment_of,
                                        const std::vector<double>& t, double slack_mm,
                                        std::vector<double>* bound) {
  const size_t n = segment_of.size();
  std::vector<double> ratio(n > 0 ? n - 1 : 0, 0.0);
  if (bound != nullptr) bound->assign(ratio.size(), 0.0);
  auto polygon = [&](int k) {
    const Bezier3& b = segments[static_cast<size_t>(k)];
    return (b.b[1] - b.b[0]).norm() + (b.b[2] - b.b[1]).norm() + (b.b[3] - b.b[2]).norm();
  };
  for (size_t i = 0; i + 1 < n; ++i) {
    const int a = segment_of[i], b = segment_of[i + 1];
    double length = 0.0;
    if (a == b) {
      length = PieceLengthBound(power[static_cast<size_t>(a)], t[i], t[i + 1]);
    } else {
      length = PieceLengthBound(power[static_cast<size_t>(a)], t[i], 1.0) +
               PieceLengthBound(power[static_cast<size_t>(b)], 0.0, t[i + 1]);
      for (int k = a + 1; k < b; ++k) length += polygon(k);
    }
    const double chord =
        (samples.row(static_cast<Eigen::Index>(i + 1)) - samples.row(static_cast<Eigen::Index>(i)))
            .norm();
    ratio[i] = length / (chord + slack_mm);
    if (bound != nullptr) (*bound)[i] = length;
  }
  return ratio;
}

}  // namespace mocap::internal
