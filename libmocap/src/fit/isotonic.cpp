#include "mocap/fit/isotonic.h"

#include <cstddef>

namespace mocap {

std::vector<double> IsotonicRegression(const std::vector<double>& y) {
  // Blocks of pooled values: mean and count; merge backwards while they decrease.
  std::vector<double> mean;
  std::vector<std::size_t> count;
  mean.reserve(y.size());
  count.reserve(y.size());
  for (double v : y) {
    mean.push_back(v);
    count.push_back(1);
    while (mean.size() > 1 && mean[mean.size() - 2] > mean.back()) {
      const std::size_t n = count.back() + count[count.size() - 2];
      const double m =
          (mean.back() * count.back() + mean[mean.size() - 2] * count[count.size() - 2]) / n;
      mean.pop_back();
      count.pop_back();
      mean.back() = m;
      count.back() = n;
    }
  }
  std::vector<double> out;
  out.reserve(y.size());
  for (std::size_t b = 0; b < mean.size(); ++b) out.insert(out.end(), count[b], mean[b]);
  return out;
}

}  // namespace mocap
