// A joint's rotation path on its sphere (the paper's section 9: "the rotation of the object
// could be represented as a path along the surface of a sphere ... and tick-marks adjusted
// along this path"). A direction fixed in the joint's frame (towards its child, say) is
// carried by the rotation motion, R(t) a, and traced on the unit sphere around the joint,
// seen from a chosen direction (orthographic): the sphere's outline with its meridians and
// parallels every 30 degrees, the trace (the near side solid, the far side pale), ticks
// across it at equal time steps (their spacing shows the angular speed, as the marker paths'
// ticks show the speed), the start and end marked green and red as the edit range's bars are.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "mocap/skeleton/rotation_motion.h"
#include "mocap/status.h"

namespace mocap::plot {

struct RotationViewOptions {
  int width_px = 640;
  int height_px = 640;
  // The direction in the joint's frame whose image is traced; normalised (not zero).
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
  // The world's up axis for the viewpoint (as the take's: y for BVH, z otherwise).
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  // Where the viewer stands, around the up axis from the world's first horizontal axis
  // (x for y-up and z-up alike) and above the horizon (degrees).
  double azimuth_deg = 30.0;
  double elevation_deg = 20.0;
  // Instead of the two above: stand where the trace is, in the direction of its mean (its
  // elevation kept within 80 degrees of the horizon), so that it lies on the near side
  // facing the viewer; the given angles when the trace has no mean direction (it sweeps
  // the whole sphere).
  bool face_the_trace = true;
  double tick_interval_s = 1.0 / 30.0;  // ticks every this many seconds from the start
  int max_ticks = 2000;                 // more than this: the interval is doubled until fewer
  // Of the trace; but at most 32 per pixel of the joint's turn on the sphere (and 2^20 in
  // all), so that a long take's trace costs what the picture shows, not what its seconds
  // would.
  double samples_per_s = 480.0;
  // Drawn as a dot in black (the current pose), when given and within the motion.
  std::optional<double> current_time_s;
  std::string title;
  // An error naming the first field out of its range: width_px and height_px in [64, 16384],
  // axis finite and not zero, up finite and not zero, azimuth and elevation finite (elevation
  // in [-89, 89]), tick_interval_s positive, max_ticks in [1, 100000], samples_per_s in
  // (0, 1e5], current_time_s finite when given.
  Status Validate() const;
};

struct RotationView {
  cv::Mat image;  // 8-bit BGR
  // The projection the picture used: a unit vector v (world frame) is drawn at
  // centre + radius (v . right, -(v . screen_up)); v . toward_viewer > 0 is the near side.
  cv::Point2d centre;
  double radius_px = 0.0;
  Eigen::Vector3d right, screen_up, toward_viewer;
  cv::Point2d ToPixel(const Eigen::Vector3d& v) const {
    return {centre.x + radius_px * v.dot(right), centre.y - radius_px * v.dot(screen_up)};
  }
};

Result<RotationView> DrawRotationView(const RotationMotion& motion,
                                      const RotationViewOptions& options = {});

}  // namespace mocap::plot
