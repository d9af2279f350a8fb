// The edit range's bars (the paper's section 6: a green bar at the range's start and a red
// one at its end, "their orientation from Q's Frenet frame"): each a segment in the world,
// centred on P(t), along Q's principal normal N there, of a fixed length on screen at P's
// depth, and drawn as it projects. Where N looks almost straight at the camera (the bar
// would shrink to a dot) or projects along the path on screen, it lies along the binormal
// B = T x N instead; where B fails too, or Q is straight (no curvature, no N), it lies
// across the path on screen, as `mocap plot` draws it.
#pragma once

#include <Eigen/Core>

#include "mocap/motion/motion.h"
#include "mocap/scene/camera.h"

namespace mocap::view {

struct RangeBarOptions {
  double length_px = 36.0;  // the bar's length on screen when it lies in the film plane
  // Q counts as straight where its curvature is below this (1/mm: a radius over 100 m).
  double min_curvature_per_mm = 1e-5;
  // N (then B) is used while it keeps at least this fraction of its length on screen and
  // stands at least this far from the path's direction on screen (a bar along the path
  // would not be told from it).
  double min_screen_fraction = 0.4;
  double min_angle_to_path_deg = 30.0;
};

enum class BarOrientation { kNormal, kBinormal, kAcrossOnScreen };
const char* BarOrientationName(BarOrientation o);  // "normal", "binormal", "screen"

struct RangeBar {
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();  // ends, px
  BarOrientation orientation = BarOrientation::kAcrossOnScreen;
};

// The bar at time t of `piece` through `camera`; false when P(t) is behind the camera or
// nothing there can be seen.
bool RangeBarAt(const Motion& piece, double t, const Camera& camera, RangeBar* bar,
                const RangeBarOptions& options = {});

}  // namespace mocap::view
