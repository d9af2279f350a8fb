#include "mocap/plot/view.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "option_checks.h"

namespace mocap::plot {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNearMm = 1.0;  // perspective views see nothing nearer the eye's plane

struct Axes2 {
  Eigen::Vector3d right, up;
};

Axes2 OrthoAxes(ViewKind kind) {
  switch (kind) {
    case ViewKind::kSide:
      return {Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
    case ViewKind::kTop:
      return {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()};
    default:
      return {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()};
  }
}

}  // namespace

Result<ViewKind> ParseViewKind(const std::string& name) {
  if (name == "front") return ViewKind::kFront;
  if (name == "side") return ViewKind::kSide;
  if (name == "top") return ViewKind::kTop;
  if (name == "perspective") return ViewKind::kPerspective;
  return Status(ErrorCode::kInvalidArgument,
                "unknown view '" + name + "' (expected front, side, top or perspective)");
}

const char* ViewKindName(ViewKind kind) {
  switch (kind) {
    case ViewKind::kFront:
      return "front";
    case ViewKind::kSide:
      return "side";
    case ViewKind::kTop:
      return "top";
    case ViewKind::kPerspective:
      return "perspective";
  }
  return "?";
}

namespace {

// An error naming the camera's first field out of its range (ViewOptions::camera).
Status CheckCamera(const ViewOptions& o) {
  using namespace internal;
  if (!o.camera) return Status::Ok();
  const Camera& c = *o.camera;
  if (o.kind != ViewKind::kPerspective)
    return Refused("ViewOptions::camera", "only for a perspective view", ViewKindName(o.kind));
  if (c.width_px != o.width_px || c.height_px != o.height_px)
    return Refused("ViewOptions::camera", "the view's size",
                   std::to_string(c.width_px) + " x " + std::to_string(c.height_px) + " px");
  if (!(c.vertical_fov_deg > 0.0 && c.vertical_fov_deg < 180.0))
    return Refused("ViewOptions::camera.vertical_fov_deg", "in (0, 180)",
                   NumberText(c.vertical_fov_deg));
  const Eigen::Vector3d sight = c.target - c.eye;
  if (!c.eye.allFinite() || !c.target.allFinite() || !c.up.allFinite() || !(sight.norm() > 0.0) ||
      !(sight.normalized().cross(c.up).norm() > 1e-9 * c.up.norm()))
    return Refused("ViewOptions::camera", "an eye apart from its target and an up across the sight",
                   "a degenerate camera");
  return Status::Ok();
}

}  // namespace

Status ViewOptions::Validate() const {
  using namespace internal;
  const int max_margin = (std::min(width_px, height_px) - 1) / 2;
  return FirstError({
      CheckInt("ViewOptions::width_px", width_px, 1, kMaxPictureSidePx),
      CheckInt("ViewOptions::height_px", height_px, 1, kMaxPictureSidePx),
      CheckInt("ViewOptions::margin_px", margin_px, 0, std::max(0, max_margin)),
      CheckFinite("ViewOptions::azimuth_deg", azimuth_deg),
      CheckFinite("ViewOptions::elevation_deg", elevation_deg),
      distance_mm ? CheckPositive("ViewOptions::distance_mm", *distance_mm,
                                  std::numeric_limits<double>::max(), "fit everything")
                  : Status::Ok(),
      CheckCamera(*this),
  });
}

View View::Fit(const ViewOptions& o, const Eigen::Vector3d& lo_in, const Eigen::Vector3d& hi_in) {
  View v;
  v.options_ = o;
  Eigen::Vector3d lo = lo_in, hi = hi_in;
  if (!lo.allFinite() || !hi.allFinite()) lo.setZero(), hi.setConstant(1.0);
  for (int a = 0; a < 3; ++a) {
    if (hi[a] - lo[a] < 1.0) lo[a] -= 0.5, hi[a] += 0.5;  // a flat scene still gets a scale
  }
  v.centre_ = 0.5 * (lo + hi);
  const double usable_w = std::max(10, o.width_px - 2 * o.margin_px),
               usable_h = std::max(10, o.height_px - 2 * o.margin_px);
  if (o.kind != ViewKind::kPerspective) {
    const Axes2 axes = OrthoAxes(o.kind);
    const Eigen::Vector3d half = 0.5 * (hi - lo);
    const double w = 2.0 * half.cwiseProduct(axes.right.cwiseAbs()).sum();
    const double h = 2.0 * half.cwiseProduct(axes.up.cwiseAbs()).sum();
    v.mm_per_px_ = std::max(w / usable_w, h / usable_h);
    return v;
  }
  if (o.camera) {
    // The caller's camera, as it is.
    v.camera_ = *o.camera;
    v.mm_per_px_ = (v.camera_.target - v.camera_.eye).norm() / v.camera_.FocalPx();
    return v;
  }
  const double az = o.azimuth_deg * kPi / 180.0, el = o.elevation_deg * kPi / 180.0;
  const Eigen::Vector3d dir(std::cos(el) * std::sin(az), -std::cos(el) * std::cos(az),
                            std::sin(el));
  const double radius = 0.5 * (hi - lo).norm();
  Camera& c = v.camera_;
  c.width_px = o.width_px;
  c.height_px = o.height_px;
  c.vertical_fov_deg = 45.0;
  const double half_fov = 0.5 * c.vertical_fov_deg * kPi / 180.0;
  const double fit =
      radius / std::sin(half_fov * std::min(1.0, static_cast<double>(usable_h) / o.height_px)) *
      std::max(1.0, static_cast<double>(o.height_px) / o.width_px);
  double distance = o.distance_mm ? *o.distance_mm : fit;
  c.target = v.centre_;
  c.up = std::abs(dir.z()) > 0.999 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  c.eye = v.centre_ + distance * dir;
  if (!o.distance_mm) {
    // Fit all: move in until the box's corners fill the usable area (the sphere around the
    // box is loose for a long, thin scene such as a walk).
    for (int pass = 0; pass < 3; ++pass) {
      double fill = 0.0;
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d p((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                                (corner & 4) ? hi.z() : lo.z());
        if ((p - c.eye).dot(c.Forward()) <= 0.0) {
          fill = 0.0;
          break;
        }
        const Eigen::Vector2d px = c.Project(p);
        fill = std::max({fill, std::abs(px.x() - 0.5 * o.width_px) / (0.5 * usable_w),
                         std::abs(px.y() - 0.5 * o.height_px) / (0.5 * usable_h)});
      }
      if (!(fill > 0.0)) break;
      distance = std::max(radius * 1.05, distance * fill);
      c.eye = v.centre_ + distance * dir;
    }
  }
  v.mm_per_px_ = distance / c.FocalPx();
  return v;
}

Eigen::Vector2d View::Project(const Eigen::Vector3d& p) const {
  if (options_.kind == ViewKind::kPerspective) {
    // Through a caller's camera (a viewer's, which may be inside the scene), nothing within
    // 1 mm of the eye's plane or behind it is seen: it would project mirrored, or beyond any
    // picture's coordinates. (A placed camera keeps its pictures as they always were.)
    if (options_.camera && !((p - camera_.eye).dot(camera_.Forward()) > kNearMm))
      return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
    return camera_.Project(p);
  }
  const Axes2 axes = OrthoAxes(options_.kind);
  const Eigen::Vector3d d = p - centre_;
  return {0.5 * options_.width_px + d.dot(axes.right) / mm_per_px_,
          0.5 * options_.height_px - d.dot(axes.up) / mm_per_px_};
}

Eigen::Vector2d View::ScreenDirection(const Eigen::Vector3d& p, const Eigen::Vector3d& step) const {
  const Eigen::Vector2d d = Project(p + step) - Project(p - step);
  return d.norm() > 1e-12 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d::Zero();
}

double View::HorizontalValue(double x_px) const {
  return centre_.dot(OrthoAxes(options_.kind).right) +
         (x_px - 0.5 * options_.width_px) * mm_per_px_;
}

double View::VerticalValue(double y_px) const {
  return centre_.dot(OrthoAxes(options_.kind).up) - (y_px - 0.5 * options_.height_px) * mm_per_px_;
}

std::string View::HorizontalAxis() const {
  switch (options_.kind) {
    case ViewKind::kSide:
      return "y (mm)";
    case ViewKind::kPerspective:
      return "";
    default:
      return "x (mm)";
  }
}

std::string View::VerticalAxis() const {
  switch (options_.kind) {
    case ViewKind::kTop:
      return "y (mm)";
    case ViewKind::kPerspective:
      return "";
    default:
      return "z (mm)";
  }
}

}  // namespace mocap::plot
