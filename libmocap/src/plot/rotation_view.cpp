#include "mocap/plot/rotation_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "mocap/plot/chart.h"
#include "mocap/plot/palette.h"
#include "option_checks.h"

namespace mocap::plot {

Status RotationViewOptions::Validate() const {
  using internal::CheckInt;
  using internal::Refused;
  if (Status s =
          CheckInt("RotationViewOptions::width_px", width_px, 64, internal::kMaxPictureSidePx);
      !s.ok())
    return s;
  if (Status s =
          CheckInt("RotationViewOptions::height_px", height_px, 64, internal::kMaxPictureSidePx);
      !s.ok())
    return s;
  const auto nonzero = [](const Eigen::Vector3d& v) { return v.allFinite() && v.norm() > 1e-12; };
  if (!nonzero(axis)) return Refused("RotationViewOptions::axis", "finite and not zero", "zero");
  if (!nonzero(up)) return Refused("RotationViewOptions::up", "finite and not zero", "zero");
  if (Status s = internal::CheckFinite("RotationViewOptions::azimuth_deg", azimuth_deg); !s.ok())
    return s;
  if (!(elevation_deg >= -89.0 && elevation_deg <= 89.0))
    return Refused("RotationViewOptions::elevation_deg", "in [-89, 89]",
                   internal::NumberText(elevation_deg));
  if (Status s = internal::CheckPositive("RotationViewOptions::tick_interval_s", tick_interval_s);
      !s.ok())
    return s;
  if (Status s = CheckInt("RotationViewOptions::max_ticks", max_ticks, 1, 100000); !s.ok())
    return s;
  if (Status s = internal::CheckPositive("RotationViewOptions::samples_per_s", samples_per_s, 1e5);
      !s.ok())
    return s;
  if (current_time_s) {
    if (Status s = internal::CheckFinite("RotationViewOptions::current_time_s", *current_time_s);
        !s.ok())
      return s;
  }
  return Status::Ok();
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// A number with four significant digits ("0.03333").
std::string Short(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", v);
  return text;
}
constexpr int kTitlePx = 34;
const cv::Scalar kNearGrid(205, 205, 205), kFarGrid(236, 236, 236), kFarTrace(225, 200, 160);
const cv::Scalar kTrace = kBlue;

// A curve on the sphere, split into its near and far parts (each segment by the side of
// its midpoint; NaN points break each polyline where the curve passes to the other side).
void SplitBySide(const RotationView& v, const std::vector<Eigen::Vector3d>& points,
                 std::vector<cv::Point2d>* near, std::vector<cv::Point2d>* far) {
  const cv::Point2d gap(std::nan(""), std::nan(""));
  int last = -1;  // the side of the previous segment: 1 near, 0 far
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    const int side = (points[i] + points[i + 1]).dot(v.toward_viewer) >= 0.0 ? 1 : 0;
    std::vector<cv::Point2d>* list = side == 1 ? near : far;
    if (side != last) {
      if (!list->empty()) list->push_back(gap);
      list->push_back(v.ToPixel(points[i]));
    }
    list->push_back(v.ToPixel(points[i + 1]));
    last = side;
  }
}

void DrawSphereCurve(cv::Mat& img, const RotationView& v, const std::vector<Eigen::Vector3d>& pts,
                     const cv::Scalar& near_colour, const cv::Scalar& far_colour, int near_px,
                     int far_px, bool far_pass) {
  std::vector<cv::Point2d> near, far;
  SplitBySide(v, pts, &near, &far);
  if (far_pass)
    DrawPolyline(img, far, far_colour, far_px);
  else
    DrawPolyline(img, near, near_colour, near_px);
}

// The meridians (through the up axis) and parallels every 30 degrees.
std::vector<std::vector<Eigen::Vector3d>> GridCircles(const Eigen::Vector3d& up,
                                                      const Eigen::Vector3d& h1,
                                                      const Eigen::Vector3d& h2) {
  std::vector<std::vector<Eigen::Vector3d>> circles;
  constexpr int kSteps = 180;
  for (int lon = 0; lon < 180; lon += 30) {
    const double l = lon * kPi / 180.0;
    const Eigen::Vector3d across = std::cos(l) * h1 + std::sin(l) * h2;
    std::vector<Eigen::Vector3d> c;
    for (int i = 0; i <= kSteps; ++i) {
      const double a = 2.0 * kPi * i / kSteps;
      c.push_back(std::cos(a) * up + std::sin(a) * across);
    }
    circles.push_back(std::move(c));
  }
  for (int lat = -60; lat <= 60; lat += 30) {
    const double b = lat * kPi / 180.0;
    std::vector<Eigen::Vector3d> c;
    for (int i = 0; i <= kSteps; ++i) {
      const double a = 2.0 * kPi * i / kSteps;
      c.push_back(std::sin(b) * up + std::cos(b) * (std::cos(a) * h1 + std::sin(a) * h2));
    }
    circles.push_back(std::move(c));
  }
  return circles;
}

// The trace's sample count: samples_per_s over the motion's time, but no more than the
// picture can show. The traced direction moves on the sphere by at most the angle the
// rotation turns (motion.graph()'s distance, degrees), so kSamplesPerPx samples per pixel of
// that turn at the sphere's largest radius draw it far finer than a pixel, however long the
// take lasts (a 30-frame take at a frame every 1000 s would be 14 million samples at 480 per
// second). The bound is loose enough that ordinary takes (a turn of 90 degrees in 30 s) keep
// their time-based count and their pictures; kMaxTraceSamples caps a motion that spins a
// joint round and round (24 MB of points).
int TraceSamples(const RotationMotion& motion, const RotationViewOptions& o) {
  constexpr double kSamplesPerPx = 32.0, kMinSamples = 64.0, kMaxTraceSamples = 1 << 20;
  const double t0 = motion.StartTime(), t1 = motion.EndTime();
  const double by_time = (t1 - t0) * o.samples_per_s;
  const double turn_deg = std::abs(motion.graph().Distance(t1) - motion.graph().Distance(t0));
  const double radius_px = 0.5 * std::max(o.width_px, o.height_px);
  const double by_pixels = kMinSamples + kSamplesPerPx * turn_deg * kPi / 180.0 * radius_px;
  double n = std::min(by_time, std::isfinite(by_pixels) ? by_pixels : kMaxTraceSamples);
  n = std::isfinite(n) ? std::clamp(std::ceil(n), 2.0, kMaxTraceSamples) : kMaxTraceSamples;
  return static_cast<int>(n);
}

// Ticks across the trace at equal time steps (doubled until there are at most max_ticks);
// returns the step.
double DrawTicks(const RotationMotion& motion, const RotationViewOptions& o,
                 const Eigen::Vector3d& axis, RotationView* view) {
  const RotationView& v = *view;
  cv::Mat& img = view->image;
  const double t0 = motion.StartTime(), t1 = motion.EndTime();
  double interval = o.tick_interval_s;
  while ((t1 - t0) / interval + 1.0 > o.max_ticks) interval *= 2.0;
  const double eps = std::min(1e-3, 0.25 * interval);
  for (int k = 0;; ++k) {
    const double t = t0 + k * interval;
    if (t > t1 + 1e-12) break;
    const Eigen::Vector3d p = motion.Orientation(t) * axis;
    const cv::Point2d at = v.ToPixel(p);
    const cv::Point2d d = v.ToPixel(motion.Orientation(std::min(t1, t + eps)) * axis) -
                          v.ToPixel(motion.Orientation(std::max(t0, t - eps)) * axis);
    const double len = std::hypot(d.x, d.y);
    const bool near = p.dot(v.toward_viewer) >= 0.0;
    const cv::Scalar colour = near ? kBlack : kGrey;
    if (len < 1e-9) {
      cv::circle(img, at, 2, colour, cv::FILLED, cv::LINE_AA);
      continue;
    }
    const cv::Point2d across(-d.y / len * 5.0, d.x / len * 5.0);
    DrawPolyline(img, {at - across, at + across}, colour, 1);
  }
  return interval;
}

}  // namespace

Result<RotationView> DrawRotationView(const RotationMotion& motion, const RotationViewOptions& o) {
  if (Status s = o.Validate(); !s.ok()) return s;
  if (!(motion.EndTime() > motion.StartTime()))
    return Status(ErrorCode::kInvalidArgument, "the rotation motion spans no time");
  const Eigen::Vector3d up = o.up.normalized(), axis = o.axis.normalized();
  // The horizontal axes: the world's x (or z when up is along x) made level, and its turn.
  Eigen::Vector3d h1 = Eigen::Vector3d::UnitX();
  if (std::abs(h1.dot(up)) > 0.9) h1 = Eigen::Vector3d::UnitZ();
  h1 = (h1 - h1.dot(up) * up).normalized();
  const Eigen::Vector3d h2 = up.cross(h1);

  // The trace, sampled.
  const double t0 = motion.StartTime(), t1 = motion.EndTime();
  const int n = TraceSamples(motion, o);
  std::vector<Eigen::Vector3d> trace;
  trace.reserve(static_cast<size_t>(n) + 1);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i <= n; ++i) {
    trace.push_back(motion.Orientation(t0 + (t1 - t0) * i / n) * axis);
    mean += trace.back() / (n + 1);
  }
  double az = o.azimuth_deg * kPi / 180.0, el = o.elevation_deg * kPi / 180.0;
  if (o.face_the_trace && mean.norm() > 0.1) {
    const Eigen::Vector3d m = mean.normalized();
    el = std::clamp(std::asin(std::clamp(m.dot(up), -1.0, 1.0)), -80.0 * kPi / 180.0,
                    80.0 * kPi / 180.0);
    az = std::atan2(m.dot(h2), m.dot(h1));
  }

  RotationView v;
  v.toward_viewer = std::cos(el) * (std::cos(az) * h1 + std::sin(az) * h2) + std::sin(el) * up;
  v.right = up.cross(v.toward_viewer).normalized();
  v.screen_up = v.toward_viewer.cross(v.right);
  v.image = cv::Mat(o.height_px, o.width_px, CV_8UC3, kWhite);
  const int h = std::max(1, o.height_px - kTitlePx);
  v.centre = cv::Point2d(0.5 * o.width_px, kTitlePx + 0.5 * h);
  v.radius_px = 0.44 * std::min(o.width_px, h);
  cv::Mat& img = v.image;

  const std::vector<std::vector<Eigen::Vector3d>> grid = GridCircles(up, h1, h2);
  for (const auto& c : grid) DrawSphereCurve(img, v, c, kNearGrid, kFarGrid, 1, 1, true);
  DrawSphereCurve(img, v, trace, kTrace, kFarTrace, 2, 1, true);
  cv::circle(img, v.centre, static_cast<int>(std::lround(v.radius_px)), kGrey, 1, cv::LINE_AA);
  for (const auto& c : grid) DrawSphereCurve(img, v, c, kNearGrid, kFarGrid, 1, 1, false);
  DrawSphereCurve(img, v, trace, kTrace, kFarTrace, 2, 1, false);

  const double interval = DrawTicks(motion, o, axis, &v);
  cv::circle(img, v.ToPixel(trace.front()), 5, kBluishGreen, cv::FILLED, cv::LINE_AA);
  cv::circle(img, v.ToPixel(trace.back()), 5, kVermillion, cv::FILLED, cv::LINE_AA);
  if (o.current_time_s && *o.current_time_s >= t0 && *o.current_time_s <= t1)
    cv::circle(img, v.ToPixel(motion.Orientation(*o.current_time_s) * axis), 5, kBlack, cv::FILLED,
               cv::LINE_AA);
  DrawText(img, o.title, {10, 20}, 0.55, kBlack);
  DrawText(img,
           "ticks every " + Short(interval) + " s; " +
               internal::NumberText(
                   std::round(10.0 * (motion.graph().Distance(t1) - motion.graph().Distance(t0))) /
                   10.0) +
               " deg travelled; far side pale",
           {10.0, o.height_px - 10.0}, 0.4, kBlack);
  return v;
}

}  // namespace mocap::plot
