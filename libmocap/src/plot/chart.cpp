#include "mocap/plot/chart.h"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "mocap/plot/palette.h"

namespace mocap::plot {
namespace {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV's drawing
constexpr double kScale = 1 << kShift;

cv::Point Fixed(cv::Point2d p) {
  return {static_cast<int>(std::lround(p.x * kScale)), static_cast<int>(std::lround(p.y * kScale))};
}

std::string TickText(double v, double step) {
  char text[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(text, sizeof(text), "%.*f", decimals, std::abs(v) < 1e-12 * step ? 0.0 : v);
  return text;
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / std::max(1, count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    ticks.push_back(v);
  return ticks;
}

void DrawText(cv::Mat& image, const std::string& text, cv::Point2d at, double scale,
              const cv::Scalar& colour, int align, int thickness) {
  int baseline = 0;
  const cv::Size size =
      cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
  const double x = align < 0 ? at.x : (align == 0 ? at.x - 0.5 * size.width : at.x - size.width);
  cv::putText(image, text,
              cv::Point(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(at.y))),
              cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

void DrawPolyline(cv::Mat& image, const std::vector<cv::Point2d>& points, const cv::Scalar& colour,
                  int thickness) {
  std::vector<cv::Point> run;
  auto flush = [&] {
    if (run.size() >= 2) cv::polylines(image, run, false, colour, thickness, cv::LINE_AA, kShift);
    run.clear();
  };
  // Points closer than a pixel to the last one kept add nothing at this resolution and
  // cost a thick antialiased joint each: they are passed over (the last point of a run is
  // always kept).
  cv::Point2d kept(NAN, NAN), pending(NAN, NAN);
  auto keep = [&](const cv::Point2d& p) {
    run.push_back(Fixed(p));
    kept = p;
  };
  for (const cv::Point2d& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      if (std::isfinite(pending.x)) keep(pending);
      pending = cv::Point2d(NAN, NAN);
      flush();
      continue;
    }
    if (run.empty() || std::hypot(p.x - kept.x, p.y - kept.y) >= 1.0) {
      keep(p);
      pending = cv::Point2d(NAN, NAN);
    } else {
      pending = p;
    }
  }
  if (std::isfinite(pending.x)) keep(pending);
  flush();
}

void Chart::DrawAxes(cv::Mat& image, const std::string& x_label, const std::string& y_label,
                     const std::string& title) const {
  const std::vector<double> xt = NiceTicks(x0, x1, 8), yt = NiceTicks(y0, y1, 5);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0,
               ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double x : xt) {
    const cv::Point2d p = ToPixel(x, y0);
    cv::line(image, Fixed({p.x, static_cast<double>(area.y)}), Fixed(p), kLightGrey, 1, cv::LINE_AA,
             kShift);
    cv::line(image, Fixed(p), Fixed({p.x, p.y + 5}), kBlack, 1, cv::LINE_AA, kShift);
    DrawText(image, TickText(x, xstep), {p.x, p.y + 20}, 0.4, kBlack, 0);
  }
  for (double y : yt) {
    const cv::Point2d p = ToPixel(x0, y);
    cv::line(image, Fixed(p), Fixed({static_cast<double>(area.x + area.width), p.y}), kLightGrey, 1,
             cv::LINE_AA, kShift);
    cv::line(image, Fixed({p.x - 5, p.y}), Fixed(p), kBlack, 1, cv::LINE_AA, kShift);
    DrawText(image, TickText(y, ystep), {p.x - 8, p.y + 4}, 0.4, kBlack, 1);
  }
  cv::rectangle(image, area, kBlack, 1, cv::LINE_AA);
  DrawText(image, x_label,
           {area.x + 0.5 * area.width, static_cast<double>(area.y + area.height + 40)}, 0.45,
           kBlack, 0);
  // The y label above the axis (OpenCV draws no rotated text).
  DrawText(image, y_label, {static_cast<double>(area.x), static_cast<double>(area.y - 8)}, 0.45,
           kBlack, -1);
  DrawText(image, title, {area.x + 0.5 * area.width, static_cast<double>(area.y - 26)}, 0.55,
           kBlack, 0, 1);
}

}  // namespace mocap::plot
