// A pinhole camera and the rays through its pixels: how a viewer or a picture places the
// scene on screen, and how a mouse position becomes a line in space (the paper's section
// 5). Geometry only; what a drag does with the ray is in edit/manipulation.h.
#pragma once

#include <Eigen/Core>

namespace mocap {

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit
};

// A pinhole camera looking from `eye` at `target`, `up` giving the screen's upward
// direction. Pixels: x to the right, y downwards, (0, 0) the top-left corner.
struct Camera {
  Eigen::Vector3d eye = Eigen::Vector3d(0, -3000, 1000);
  Eigen::Vector3d target = Eigen::Vector3d(0, 0, 1000);
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double vertical_fov_deg = 45.0;
  int width_px = 1280;
  int height_px = 720;

  Eigen::Vector3d Forward() const;  // unit, from eye to target
  Eigen::Vector3d Right() const;    // unit, screen x
  Eigen::Vector3d Down() const;     // unit, screen y
  double FocalPx() const;           // focal length in pixels
  // The pixel where p appears (p in front of the camera).
  Eigen::Vector2d Project(const Eigen::Vector3d& p) const;
  // The ray from the eye through a pixel.
  Ray RayThrough(const Eigen::Vector2d& pixel) const;
};

}  // namespace mocap
