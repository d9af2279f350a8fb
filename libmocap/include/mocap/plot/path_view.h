// The motion path view (the paper's sections 5 and 6): the fitted path Q of one or more
// markers as curves, the raw samples as dots, tick marks at equal time steps drawn across
// the path on screen (their spacing shows the speed, from any view), ghosts of the object
// fading as time recedes from the current time, filled gaps and removed spikes drawn
// distinctly, the edit range as a green bar at its start and a red bar at its end, and an
// earlier state (before an edit or a cleanup) drawn lighter underneath.
#pragma once

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mocap/motion/motion.h"
#include "mocap/motion/time_range.h"
#include "mocap/plot/view.h"
#include "mocap/status.h"
#include "mocap/take/take.h"

namespace mocap::plot {

struct PathLayer {
  std::string name;
  std::vector<const Motion*> pieces;  // the fitted motion, in time order
  const Track* samples = nullptr;     // raw samples as dots (optional)
  double rate_hz = 0.0;               // the samples' rows: row i at first_time_s + i / rate_hz
  double first_time_s = 0.0;
  std::vector<FrameRange> filled;  // rows filled by the fit, drawn in orange over the path
  std::vector<int64_t> outliers;   // rows removed as spikes, drawn as vermillion crosses
  bool before = false;             // an earlier state: light grey, no ticks or ghosts
  cv::Scalar colour;               // the path's colour
};

struct PathViewOptions {
  ViewOptions view;
  // Ticks at first_time + k * tick_interval_s (empty: every frame of the layer's rate),
  // thinned to a multiple so that a layer has at most max_ticks.
  std::optional<double> tick_interval_s;
  int max_ticks = 400;
  double tick_length_px = 10.0;
  // Ghosts of the object (filled circles) every ghost_interval_s before current_time_s, up
  // to ghost_span_s back; opacity 1 - (current - t) / span. 0 or NaN current time: none.
  double ghost_interval_s = 0.25;
  double ghost_span_s = 2.0;
  double current_time_s = std::numeric_limits<double>::quiet_NaN();
  double ghost_radius_px = 6.0;
  // The edit's range: bars across the path of the first layer that is not `before`.
  std::optional<TimeRange> edit_range;
  double range_bar_length_px = 36.0;
  std::string title;  // with the view's name after it, unless the view has its own camera
  // What the picture is drawn on: empty (the default) for white, else an 8-bit BGR image of
  // the view's size (a viewer's ground grid), which is copied, not changed.
  cv::Mat background;

  // An error naming the first field out of its range: the view (ViewOptions::Validate);
  // background empty or 8-bit BGR of the view's size;
  // tick_interval_s, when given, finite and positive; max_ticks at least 1; the lengths
  // (tick_length_px, ghost_radius_px, range_bar_length_px) in [0, 16384]; ghost_interval_s
  // and ghost_span_s finite and non-negative, with at most 1,000,000 ghosts in the span;
  // edit_range, when given, finite with start_s <= end_s. current_time_s may be anything.
  Status Validate() const;
};

struct PathView {
  cv::Mat image;  // 8-bit BGR
  View view;
  double tick_interval_s = 0.0;  // the interval used (after thinning)
};

// The picture, or the error of options.Validate().
Result<PathView> DrawPathView(const std::vector<PathLayer>& layers, const PathViewOptions& options);

}  // namespace mocap::plot
