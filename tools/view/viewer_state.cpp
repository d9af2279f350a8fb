#include "viewer_state.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mocap::view {
namespace {

constexpr int kStatusHeightPx = 24;

Status Refused(const char* field, const std::string& expected, const std::string& got) {
  return Status(ErrorCode::kInvalidArgument,
                fmt::format("ViewerOptions::{}: expected {}, got {}", field, expected, got));
}

}  // namespace

const char* ToolName(Tool tool) {
  switch (tool) {
    case Tool::kSelect:
      return "select";
    case Tool::kTemporal:
      return "temporal translation";
    case Tool::kSpatial:
      return "spatial translation";
    case Tool::kOrbit:
      return "orbit";
    case Tool::kPan:
      return "pan";
    case Tool::kVelocity:
      return "velocity";
    case Tool::kRangeBar:
      return "range bar";
    case Tool::kScrub:
      return "time";
    case Tool::kTimeScale:
      return "time scale";
    case Tool::kArcLengthScale:
      return "arc-length scale";
    case Tool::kSampleSpan:
      return "choose samples";
  }
  return "?";
}

Status ViewerOptions::Validate() const {
  if (!(width_px >= 320 && width_px <= 16384))
    return Refused("width_px", "[320, 16384]", std::to_string(width_px));
  if (!(height_px >= 360 && height_px <= 16384))
    return Refused("height_px", "[360, 16384]", std::to_string(height_px));
  if (!(tick_frames >= 1)) return Refused("tick_frames", "at least 1", std::to_string(tick_frames));
  if (!(max_ticks >= 1)) return Refused("max_ticks", "at least 1", std::to_string(max_ticks));
  if (!(pick_radius_px > 0.0 && pick_radius_px <= 1000.0))
    return Refused("pick_radius_px", "(0, 1000]", fmt::format("{}", pick_radius_px));
  if (!(range_half_width_s > 0.0 && range_half_width_s <= 3600.0))
    return Refused("range_half_width_s", "(0, 3600]", fmt::format("{}", range_half_width_s));
  if (!(drag_threshold_px >= 0.0 && drag_threshold_px <= 1000.0))
    return Refused("drag_threshold_px", "[0, 1000]", fmt::format("{}", drag_threshold_px));
  return Status::Ok();
}

FrameLayout LayoutOf(const ViewerOptions& o) {
  FrameLayout l;
  l.timeline_height_px = std::max(200, static_cast<int>(0.28 * o.height_px));
  l.status_height_px = kStatusHeightPx;
  l.scene_height_px = o.height_px - l.timeline_height_px - l.status_height_px;
  l.timeline_top_px = l.scene_height_px + l.status_height_px;
  return l;
}

void ViewerState::SetFindings(std::vector<MarkerFindings> found) {
  findings = std::move(found);
  warnings = WarningsOf(document.take(), findings);
}

int ViewerState::SceneHeightPx() const { return LayoutOf(options).scene_height_px; }

int64_t ViewerState::Frame() const {
  return static_cast<int64_t>(std::llround(time_s * document.rate_hz()));
}

double ViewerState::TimeOfFrame(int64_t frame) const {
  return static_cast<double>(frame) / document.rate_hz();
}

int64_t ViewerState::FirstFrame() const { return document.take().first_frame; }

int64_t ViewerState::LastFrame() const {
  const Take& take = document.take();
  return take.first_frame + take.FrameCount() - 1 +
         static_cast<int64_t>(std::floor(document.duration_change_s() * document.rate_hz() + 1e-6));
}

const Motion* PieceAt(const MarkerMotions& marker, double t) {
  for (const Motion& p : marker.pieces) {
    if (t >= p.StartTime() && t <= p.EndTime()) return &p;
  }
  return nullptr;
}

Eigen::Vector3d ViewerState::PositionAt(size_t marker) const {
  const Motion* piece = PieceAt(Shown()[marker], time_s);
  return piece ? piece->Position(time_s)
               : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
}

bool ViewerState::IsSelected(size_t marker) const {
  return std::find(selection.begin(), selection.end(), marker) != selection.end();
}

double ViewerState::TickIntervalS(size_t marker) const {
  const double interval = options.tick_frames / document.rate_hz();
  const std::vector<Motion>& pieces = Shown()[marker].pieces;
  if (pieces.empty()) return interval;
  const double count = (pieces.back().EndTime() - pieces.front().StartTime()) / interval;
  return count > options.max_ticks ? interval * std::ceil(count / options.max_ticks) : interval;
}

double ViewerState::NextTickTime(size_t marker) const {
  const double base = document.take().StartTime(), interval = TickIntervalS(marker);
  return base + (std::floor((time_s - base) / interval + 1e-9) + 1.0) * interval;
}

namespace {

void AddToBox(const MarkerMotions& m, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  for (const Motion& p : m.pieces) {
    for (const Bezier3& seg : p.path().curve().segments()) {
      for (const Eigen::Vector3d& b : seg.b) *lo = lo->cwiseMin(b), *hi = hi->cwiseMax(b);
    }
  }
}

}  // namespace

void ViewerState::SceneBox(Eigen::Vector3d* lo, Eigen::Vector3d* hi) const {
  *lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  *hi = -*lo;
  for (const MarkerMotions& m : Shown()) AddToBox(m, lo, hi);
}

void ViewerState::SelectionBox(Eigen::Vector3d* lo, Eigen::Vector3d* hi) const {
  if (selection.empty()) return SceneBox(lo, hi);
  *lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  *hi = -*lo;
  for (size_t k : selection) AddToBox(Shown()[k], lo, hi);
}

}  // namespace mocap::view
