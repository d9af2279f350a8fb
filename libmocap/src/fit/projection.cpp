#include "fit/projection.h"

#include <algorithm>
#include <cmath>

#include "fit/sample_ranges.h"

namespace mocap::internal {

double MeasureDistances(const std::vector<Bezier3>& segments, const Eigen::MatrixX3d& samples,
                        const std::vector<int>& segment_of, std::vector<double>* t,
                        std::vector<double>* distance) {
  const int count = static_cast<int>(segments.size());
  std::vector<PowerCubic> power;
  power.reserve(segments.size());
  for (const Bezier3& b : segments) power.emplace_back(b);
  distance->resize(segment_of.size());
  // Each sample from its own (t, segment) alone: in parallel ranges, the same to the bit.
  ForEachSampleRange(segment_of.size(), [&](size_t first, size_t last) {
    for (size_t i = first; i < last; ++i) {
      const int k = segment_of[i];
      const PowerCubic& own = power[static_cast<size_t>(k)];
      const Eigen::Vector3d p = samples.row(static_cast<Eigen::Index>(i)).transpose();
      double best = 0.0;
      (*t)[i] = ProjectOnCubic(own, p, (*t)[i], &best);
      // A neighbour can only be closer if its box is; start from the end it shares with
      // this segment, and from its middle.
      for (int other : {k - 1, k + 1}) {
        if (other < 0 || other >= count) continue;
        if (ControlBoxDistance2(segments[static_cast<size_t>(other)], p) >= best) continue;
        const PowerCubic& b = power[static_cast<size_t>(other)];
        for (double start : {other < k ? 1.0 : 0.0, 0.5}) {
          double d2 = 0.0;
          ProjectOnCubic(b, p, start, &d2);
          best = std::min(best, d2);
        }
      }
      (*distance)[i] = std::sqrt(best);
    }
  });
  double max = 0.0;
  for (const double d : *distance) max = std::max(max, d);
  return max;
}

namespace {

double PolygonLength(const Bezier3& b) {
  return (b.b[1] - b.b[0]).norm() + (b.b[2] - b.b[1]).norm() + (b.b[3] - b.b[2]).norm();
}

}  // namespace

double BetweenSampleLength(const std::vector<PowerCubic>& power,
                           const std::vector<Bezier3>& segments, const std::vector<int>& segment_of,
                           const std::vector<double>& t, size_t i) {
  const int a = segment_of[i], b = segment_of[i + 1];
  if (a == b) return PieceLengthBound(power[static_cast<size_t>(a)], t[i], t[i + 1]);
  double length = PieceLengthBound(power[static_cast<size_t>(a)], t[i], 1.0) +
                  PieceLengthBound(power[static_cast<size_t>(b)], 0.0, t[i + 1]);
  for (int k = a + 1; k < b; ++k) length += PolygonLength(segments[static_cast<size_t>(k)]);
  return length;
}

double BetweenSampleRatio(const std::vector<PowerCubic>& power,
                          const std::vector<Bezier3>& segments, const Eigen::MatrixX3d& samples,
                          const std::vector<int>& segment_of, const std::vector<double>& t,
                          double slack_mm, size_t i) {
  const double length = BetweenSampleLength(power, segments, segment_of, t, i);
  const double chord =
      (samples.row(static_cast<Eigen::Index>(i + 1)) - samples.row(static_cast<Eigen::Index>(i)))
          .norm();
  return length / (chord + slack_mm);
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
  ForEachSampleRange(ratio.size(), [&](size_t first, size_t last) {
    for (size_t i = first; i < last; ++i) {
      const double length = BetweenSampleLength(power, segments, segment_of, t, i);
      const double chord = (samples.row(static_cast<Eigen::Index>(i + 1)) -
                            samples.row(static_cast<Eigen::Index>(i)))
                               .norm();
      ratio[i] = length / (chord + slack_mm);
      if (bound != nullptr) (*bound)[i] = length;
    }
  });
  return ratio;
}

}  // namespace mocap::internal
