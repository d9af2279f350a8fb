// Isotonic regression: the non-decreasing sequence closest to the data in least squares
// (pool adjacent violators, O(n)). Used to keep the motion graph S from ever stepping back.
#pragma once

#include <vector>

namespace mocap {

// Returns y' non-decreasing minimising sum (y'_i - y_i)^2.
std::vector<double> IsotonicRegression(const std::vector<double>& y);

}  // namespace mocap
