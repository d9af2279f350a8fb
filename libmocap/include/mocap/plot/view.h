// How a 3D picture looks at the take: orthographic front, side and top views, or a
// perspective camera placed by azimuth, elevation and distance around what it shows ("fit
// all" when there is no distance). Every picture of the path view projects through one View,
// so that a test can project a point the same way and probe the pixel there.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "mocap/scene/camera.h"
#include "mocap/status.h"

namespace mocap::plot {

enum class ViewKind {
  kFront,        // looking along +y: x to the right, z up
  kSide,         // looking along -x: y to the right, z up
  kTop,          // looking down -z: x to the right, y up
  kPerspective,  // a Camera around the scene
};

Result<ViewKind> ParseViewKind(const std::string& name);  // front, side, top, perspective
const char* ViewKindName(ViewKind kind);

struct ViewOptions {
  ViewKind kind = ViewKind::kFront;
  int width_px = 960;
  int height_px = 640;
  // Perspective only: the camera's direction from the scene's centre (degrees; azimuth from
  // -y towards +x, elevation above the xy plane) and its distance (mm; empty fits everything).
  double azimuth_deg = 30.0;
  double elevation_deg = 20.0;
  std::optional<double> distance_mm;
  int margin_px = 60;  // kept free around the scene (axes, labels)
  // Perspective only: when given, the scene is seen through this camera as it is (an
  // interactive viewer's), instead of one placed by azimuth, elevation and distance; its
  // width_px and height_px must be the view's. Empty (the default): placed as above.
  std::optional<Camera> camera;

  // An error naming the first field out of its range: width_px and height_px in
  // [1, 16384]; margin_px at least 0 and less than half of each, so that the scene keeps
  // some room; azimuth_deg and elevation_deg finite; distance_mm, when given, finite and
  // positive; camera, when given, only with kind kPerspective, of the view's size, with a
  // vertical_fov_deg in (0, 180), an eye apart from its target and an up not along the line
  // of sight. The Draw functions that take a ViewOptions check it (View::Fit does not).
  Status Validate() const;
};

class View {
 public:
  // A view that shows the box [lo, hi] whole, with equal scale on both screen axes.
  static View Fit(const ViewOptions& options, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

  // The pixel of a point (x right, y down, sub-pixel); through a caller's camera
  // (ViewOptions::camera), NaN for a point less than 1 mm in front of its eye, or behind it.
  Eigen::Vector2d Project(const Eigen::Vector3d& p) const;
  // Screen direction of a small 3D step at p (unit, or zero where it projects to a point).
  Eigen::Vector2d ScreenDirection(const Eigen::Vector3d& p, const Eigen::Vector3d& step) const;
  // Millimetres per pixel at the scene's centre (orthographic: everywhere).
  double MmPerPixel() const { return mm_per_px_; }
  const ViewOptions& options() const { return options_; }
  // The two world axes along the screen (orthographic views), for axis labels.
  std::string HorizontalAxis() const;
  std::string VerticalAxis() const;
  // Orthographic views: the world coordinate along the screen's horizontal axis at pixel
  // column x, and along its vertical axis at pixel row y.
  double HorizontalValue(double x_px) const;
  double VerticalValue(double y_px) const;

 private:
  ViewOptions options_;
  Camera camera_;  // perspective
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  double mm_per_px_ = 1.0;
};

}  // namespace mocap::plot
