// The viewer's camera: a pinhole camera (scene/camera.h) orbiting a target, placed by
// azimuth, elevation and distance around the take's up axis. The same mocap::Camera draws
// the frame and turns the mouse into rays for the drags, so what is under the mouse is what
// the drags act on.
#pragma once

#include <Eigen/Core>

#include "mocap/plot/view.h"
#include "mocap/scene/camera.h"

namespace mocap::view {

enum class UpAxis { kY, kZ };  // BVH is y-up, C3D z-up

struct OrbitCamera {
  UpAxis up = UpAxis::kZ;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double distance_mm = 3000.0;
  // The eye's direction from the target: azimuth from the front (degrees, towards the right
  // axis) and elevation above the ground plane (degrees, clamped to [-90, 90]).
  double azimuth_deg = 30.0;
  double elevation_deg = 20.0;
  double vertical_fov_deg = 35.0;

  // The world's axes for this up axis: right (x), depth (away from a front view's eye) and up;
  // z-up: x, y, z; y-up: x, -z, y (a BVH body faces +z, towards the front view's eye).
  Eigen::Vector3d RightAxis() const;
  Eigen::Vector3d DepthAxis() const;
  Eigen::Vector3d UpVector() const;
  // The camera for a picture of width x height pixels.
  Camera ToCamera(int width_px, int height_px) const;

  // Front (az 0, el 0), side (az 90), top (el 90) or perspective (az 30, el 20).
  void SetView(plot::ViewKind kind);
  // Target and distance so that the box [lo, hi] fills the picture (kept direction).
  void FitBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int width_px, int height_px);
  // Mouse gestures in pixels: orbit turns the eye, pan moves the target with the scene under
  // the mouse, zoom divides the distance by 1.1 per notch (negative: out).
  void Orbit(double dx_px, double dy_px);
  void Pan(double dx_px, double dy_px, int width_px, int height_px);
  void Zoom(double notches);
};

}  // namespace mocap::view
