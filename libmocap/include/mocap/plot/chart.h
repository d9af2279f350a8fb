// A 2D chart: a plot area with data ranges on both axes, ticks at round numbers, labels
// with units, and the mapping from data to pixels. Drawn antialiased with OpenCV.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace mocap::plot {

// Round tick values covering [lo, hi], about `count` of them (steps of 1, 2 or 5 x 10^k).
std::vector<double> NiceTicks(double lo, double hi, int count);

// Text with OpenCV's Hershey font, antialiased; `align` -1 left, 0 centred, 1 right of x.
void DrawText(cv::Mat& image, const std::string& text, cv::Point2d at, double scale,
              const cv::Scalar& colour, int align = -1, int thickness = 1);

// A polyline through points (sub-pixel, antialiased); NaN points break it.
void DrawPolyline(cv::Mat& image, const std::vector<cv::Point2d>& points, const cv::Scalar& colour,
                  int thickness = 1);

struct Chart {
  cv::Rect area;  // the plot area
  double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;

  cv::Point2d ToPixel(double x, double y) const {
    return {area.x + (x - x0) / (x1 - x0) * area.width,
            area.y + area.height - (y - y0) / (y1 - y0) * area.height};
  }
  // Frame, grid, ticks with their values, axis labels and a title.
  void DrawAxes(cv::Mat& image, const std::string& x_label, const std::string& y_label,
                const std::string& title) const;
};

}  // namespace mocap::plot
