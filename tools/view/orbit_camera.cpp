#include "orbit_camera.h"

#include <algorithm>
#include <cmath>

namespace mocap::view {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerPx = 0.4;  // orbit speed
constexpr double kMinDistanceMm = 1.0, kMaxDistanceMm = 1e8;

double Rad(double deg) { return deg * kPi / 180.0; }

}  // namespace

Eigen::Vector3d OrbitCamera::RightAxis() const { return Eigen::Vector3d::UnitX(); }
Eigen::Vector3d OrbitCamera::DepthAxis() const {
  return up == UpAxis::kZ ? Eigen::Vector3d::UnitY() : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
}
Eigen::Vector3d OrbitCamera::UpVector() const {
  return up == UpAxis::kZ ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
}

Camera OrbitCamera::ToCamera(int width_px, int height_px) const {
  const double az = Rad(azimuth_deg), el = Rad(elevation_deg);
  // The eye's direction from the target, and the direction of rising elevation (the
  // screen's up, continuous over the poles).
  const Eigen::Vector3d dir = std::cos(el) * std::sin(az) * RightAxis() -
                              std::cos(el) * std::cos(az) * DepthAxis() + std::sin(el) * UpVector();
  const Eigen::Vector3d rise = -std::sin(el) * std::sin(az) * RightAxis() +
                               std::sin(el) * std::cos(az) * DepthAxis() +
                               std::cos(el) * UpVector();
  Camera c;
  c.target = target;
  c.eye = target + distance_mm * dir;
  c.up = rise;
  c.vertical_fov_deg = vertical_fov_deg;
  c.width_px = width_px;
  c.height_px = height_px;
  return c;
}

void OrbitCamera::SetView(plot::ViewKind kind) {
  switch (kind) {
    case plot::ViewKind::kFront:
      azimuth_deg = 0.0, elevation_deg = 0.0;
      break;
    case plot::ViewKind::kSide:
      azimuth_deg = 90.0, elevation_deg = 0.0;
      break;
    case plot::ViewKind::kTop:
      azimuth_deg = 0.0, elevation_deg = 90.0;
      break;
    case plot::ViewKind::kPerspective:
      azimuth_deg = 30.0, elevation_deg = 20.0;
      break;
  }
}

void OrbitCamera::FitBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int width_px,
                         int height_px) {
  if (!lo.allFinite() || !hi.allFinite() || (hi - lo).minCoeff() < 0.0) return;
  target = 0.5 * (lo + hi);
  const double radius = std::max(50.0, 0.5 * (hi - lo).norm());
  const double half_v = 0.5 * Rad(vertical_fov_deg);
  const double half_h = std::atan(std::tan(half_v) * width_px / std::max(1, height_px));
  distance_mm = std::clamp(1.05 * radius / std::sin(std::min(half_v, half_h)), kMinDistanceMm,
                           kMaxDistanceMm);
}

void OrbitCamera::Orbit(double dx_px, double dy_px) {
  azimuth_deg = std::remainder(azimuth_deg - kDegPerPx * dx_px, 360.0);
  elevation_deg = std::clamp(elevation_deg + kDegPerPx * dy_px, -90.0, 90.0);
}

void OrbitCamera::Pan(double dx_px, double dy_px, int width_px, int height_px) {
  const Camera c = ToCamera(width_px, height_px);
  const double mm_per_px = distance_mm / c.FocalPx();
  target -= mm_per_px * (dx_px * c.Right() + dy_px * c.Down());
}

void OrbitCamera::Zoom(double notches) {
  distance_mm = std::clamp(distance_mm / std::pow(1.1, notches), kMinDistanceMm, kMaxDistanceMm);
}

}  // namespace mocap::view
