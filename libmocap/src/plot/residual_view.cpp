#include "mocap/plot/residual_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "mocap/plot/palette.h"
#include "option_checks.h"

namespace mocap::plot {
namespace {

// The chart's corner, and the width and height left around it (px).
constexpr int kChartX = 80, kChartY = 60, kAroundWidth = 110, kAroundHeight = 120;

}  // namespace

Status ResidualViewOptions::Validate() const {
  using namespace internal;
  return FirstError({
      CheckInt("ResidualViewOptions::width_px", width_px, kAroundWidth + 1, kMaxPictureSidePx),
      CheckInt("ResidualViewOptions::height_px", height_px, kAroundHeight + 1, kMaxPictureSidePx),
  });
}

Result<ResidualView> DrawResidualView(const Eigen::VectorXd& d, double rate_hz, double first_time_s,
                                      double tolerance_mm, const std::vector<int64_t>& outliers,
                                      const ResidualViewOptions& o) {
  if (Status s = o.Validate(); !s.ok()) return s;
  ResidualView out;
  out.image = cv::Mat(o.height_px, o.width_px, CV_8UC3, kWhite);
  const Eigen::Index n = d.size();
  double top = tolerance_mm;
  std::vector<char> is_outlier(static_cast<size_t>(n), 0);
  for (int64_t r : outliers) {
    if (r >= 0 && r < n) is_outlier[static_cast<size_t>(r)] = 1;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (std::isfinite(d[i]) && !is_outlier[static_cast<size_t>(i)]) top = std::max(top, d[i]);
  }
  out.chart.area =
      cv::Rect(kChartX, kChartY, o.width_px - kAroundWidth, o.height_px - kAroundHeight);
  out.chart.x0 = first_time_s;
  out.chart.x1 = first_time_s + std::max<double>(1.0, static_cast<double>(n - 1)) / rate_hz;
  out.chart.y0 = 0.0;
  out.chart.y1 = std::max(1e-3, 1.25 * top);
  out.chart.DrawAxes(out.image, "time (s)", "|output - input| (mm)", o.title);
  std::vector<cv::Point2d> line;
  line.reserve(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = first_time_s + static_cast<double>(i) / rate_hz;
    const bool show = std::isfinite(d[i]) && !is_outlier[static_cast<size_t>(i)];
    line.push_back(show ? out.chart.ToPixel(t, d[i]) : cv::Point2d(NAN, NAN));
  }
  DrawPolyline(out.image, line, kBlue, 1);
  // The tolerance, dashed.
  const double y = out.chart.ToPixel(0, tolerance_mm).y;
  for (double x = out.chart.area.x; x < out.chart.area.x + out.chart.area.width; x += 12.0) {
    DrawPolyline(
        out.image,
        {{x, y},
         {std::min(x + 7.0, static_cast<double>(out.chart.area.x + out.chart.area.width)), y}},
        kVermillion, 1);
  }
  char label[64];
  std::snprintf(label, sizeof(label), "tolerance %.3f mm", tolerance_mm);
  DrawText(out.image, label,
           {static_cast<double>(out.chart.area.x + out.chart.area.width - 4), y - 6}, 0.4,
           kVermillion, 1);
  // Spikes: crosses at their distance, clipped into the plot.
  for (int64_t r : outliers) {
    if (r < 0 || r >= n) continue;
    const double t = first_time_s + static_cast<double>(r) / rate_hz;
    const double v = std::isfinite(d[r]) ? std::min(d[r], out.chart.y1) : out.chart.y1;
    const cv::Point2d c = out.chart.ToPixel(t, v);
    DrawPolyline(out.image, {{c.x - 4, c.y - 4}, {c.x + 4, c.y + 4}}, kVermillion, 2);
    DrawPolyline(out.image, {{c.x - 4, c.y + 4}, {c.x + 4, c.y - 4}}, kVermillion, 2);
  }
  return out;
}

}  // namespace mocap::plot
