// The residual view: per frame, the distance between a marker's input sample and its
// output (cleaned or edited) position against time, with the tolerance drawn and the
// removed spikes marked.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mocap/plot/chart.h"
#include "mocap/status.h"

namespace mocap::plot {

struct ResidualViewOptions {
  int width_px = 960;
  int height_px = 360;
  std::string title;

  // An error naming the first field out of its range: width_px in [111, 16384] and
  // height_px in [121, 16384] (the chart at least 1 px inside its margins).
  Status Validate() const;
};

struct ResidualView {
  cv::Mat image;
  Chart chart;
};

// `distance_mm`: per row (NaN where there is no pair); row i at first_time_s + i / rate_hz.
// `outliers`: rows removed as spikes, drawn as crosses at their distance (clipped at the top).
// The picture, or the error of options.Validate().
Result<ResidualView> DrawResidualView(const Eigen::VectorXd& distance_mm, double rate_hz,
                                      double first_time_s, double tolerance_mm,
                                      const std::vector<int64_t>& outliers,
                                      const ResidualViewOptions& options);

}  // namespace mocap::plot
