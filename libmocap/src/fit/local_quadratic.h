// Local quadratic least squares on evenly spaced samples as fixed weights (Savitzky-Golay):
// the fit's value at the centre of a window is a weighted sum of the window's samples, so a
// sliding fit costs one dot product per sample instead of a solve.
#pragma once

#include <vector>

namespace mocap::internal {

// Weights c_k, k = -w..w (index k + w), such that sum_k c_k y_{j+k} is the value at the
// centre of the least-squares quadratic through y_{j-w} .. y_{j+w}; with
// `leave_out_center` the centre sample is not part of the fit (its weight is 0), for
// testing a sample against its neighbours. Needs w >= 1 (w >= 2 when leaving out).
std::vector<double> QuadraticCenterWeights(int w, bool leave_out_center);

// Each value replaced by the value at its time of the least-squares quadratic in time over
// the values within w places of it (fewer at the ends). Where the w places on both sides
// are `step_s` apart (no gap), in O(1) per value from running sums (see the source);
// elsewhere by a solve. `times_s` increasing, one per value.
std::vector<double> SmoothQuadratic(const std::vector<double>& times_s,
                                    const std::vector<double>& values, int w, double step_s);

}  // namespace mocap::internal
