#include "mocap/scene/camera.h"

#include <Eigen/Geometry>
#include <cmath>

namespace mocap {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

Eigen::Vector3d Camera::Forward() const { return (target - eye).normalized(); }
Eigen::Vector3d Camera::Right() const { return Forward().cross(up).normalized(); }
Eigen::Vector3d Camera::Down() const { return Forward().cross(Right()); }
double Camera::FocalPx() const {
  return 0.5 * height_px / std::tan(0.5 * vertical_fov_deg * kPi / 180.0);
}

Eigen::Vector2d Camera::Project(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d v = p - eye;
  const double depth = v.dot(Forward());
  return Eigen::Vector2d(0.5 * width_px + FocalPx() * v.dot(Right()) / depth,
                         0.5 * height_px + FocalPx() * v.dot(Down()) / depth);
}

Ray Camera::RayThrough(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector3d d = FocalPx() * Forward() + (pixel.x() - 0.5 * width_px) * Right() +
                            (pixel.y() - 0.5 * height_px) * Down();
  return Ray{eye, d.normalized()};
}

}  // namespace mocap
