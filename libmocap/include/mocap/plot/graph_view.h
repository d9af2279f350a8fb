// The motion graph view: S(t), the distance along the path, and V(t) = S'(t), the speed,
// against time, for one or more states of a marker (before and after an edit or a
// cleanup), the edited range shaded and the edited time marked.
#pragma once

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mocap/motion/motion.h"
#include "mocap/motion/time_range.h"
#include "mocap/plot/chart.h"
#include "mocap/status.h"

namespace mocap::plot {

struct GraphSeries {
  std::string name;
  std::vector<const Motion*> pieces;
  bool before = false;  // drawn grey, underneath
  cv::Scalar colour;
};

struct GraphViewOptions {
  int width_px = 960;
  int height_px = 640;
  double samples_per_s = 240.0;                                     // curve points drawn per second
  std::optional<TimeRange> range;                                   // shaded
  double edited_time_s = std::numeric_limits<double>::quiet_NaN();  // a vertical line
  std::string title;

  // An error naming the first field out of its range: width_px in [111, 16384] and
  // height_px in [202, 16384] (each panel at least 1 px inside the margins); samples_per_s
  // in (0, 10000]; range, when given, finite with start_s <= end_s. edited_time_s: NaN (or
  // any other value that is not finite) draws no line.
  Status Validate() const;
};

struct GraphView {
  cv::Mat image;
  Chart distance;  // the S(t) panel (top)
  Chart speed;     // the V(t) panel (bottom)
};

// The picture, or the error of options.Validate().
Result<GraphView> DrawGraphView(const std::vector<GraphSeries>& series,
                                const GraphViewOptions& options);

}  // namespace mocap::plot
