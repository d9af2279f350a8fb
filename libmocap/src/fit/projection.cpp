#include "fit/projection.h"

#include <algorithm>
#include <cmath>

namespace mocap::internal {

double Project(const PowerCubic& b, const Eigen::Vector3d& p, double u) {
  double best = (b.Evaluate(u) - p).squaredNorm();
  for (int iter = 0; iter < 8; ++iter) {
    const double next = NewtonStep(b, p, u);
    const double d = (b.Evaluate(next) - p).squaredNorm();
    if (!(d < best)) break;
    best = d;
    u = next;
  }
  return u;
}

double BoxDistance2(const Bezier3& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d lo = b.b[0].cwiseMin(b.b[1]).cwiseMin(b.b[2]).cwiseMin(b.b[3]);
  const Eigen::Vector3d hi = b.b[0].cwiseMax(b.b[1]).cwiseMax(b.b[2]).cwiseMax(b.b[3]);
  return (p.cwiseMax(lo).cwiseMin(hi) - p).squaredNorm();
}

double MeasureDistances(const std::vector<Bezier3>& segments, const Eigen::MatrixX3d& samples,
                        const std::vector<int>& segment_of, std::vector<double>* t, std::vector<double>* distance) {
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
    (*t)[i] = Project(own, p, (*t)[i]);
    double best = (own.Evaluate((*t)[i]) - p).squaredNorm();
    // A neighbour can only be closer if its box is; start from the end it shares with this
    // segment, and from its middle.
    for (int other : {k - 1, k + 1}) {
      if (other < 0 || other >= count) continue;
      if (BoxDistance2(segments[static_cast<size_t>(other)], p) >= best) continue;
      const PowerCubic& b = power[static_cast<size_t>(other)];
      for (double start : {other < k ? 1.0 : 0.0, 0.5}) {
        const double u = Project(b, p, start);
        best = std::min(best, (b.Evaluate(u) - p).squaredNorm());
      }
    }
    (*distance)[i] = std::sqrt(best);
    max = std::max(max, (*distance)[i]);
  }
  return max;
}

}  // namespace mocap::internal
