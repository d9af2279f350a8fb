// The scene: ground grid, world axes, the selected paths (plot/path_view.h through the
// viewer's camera) with the fit's findings and the range's bars on them, every marker at the
// current time.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "drags.h"
#include "mocap/plot/chart.h"
#include "mocap/plot/palette.h"
#include "mocap/plot/path_view.h"
#include "mocap/plot/skeleton_view.h"
#include "range_bars.h"
#include "renderer.h"

namespace mocap::view {
namespace {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV's drawing
constexpr double kScale = 1 << kShift;
constexpr double kNearMm = 10.0;    // nothing nearer the eye than this is drawn
constexpr double kMaxDrawPx = 1e5;  // segments projecting further out are left out
constexpr int kMaxGridLines = 80;   // per direction
constexpr double kMarkerRadiusPx = 5.0;
constexpr double kRingRadiusPx = 9.0;
constexpr double kDashPx = 7.0;        // a bridged stretch: dashes and gaps this long on screen,
constexpr int kDashWidthPx = 3;        // ... the dashes this wide in the path's colour
constexpr int kFillGapPx = 5;          // ... and the gaps this wide (over the 2 px path)
constexpr double kBarClearPx = 5.0;    // ... but none this near where a range bar crosses it
constexpr double kSpikeCrossPx = 5.0;  // half the arms of a removed spike's cross

cv::Point Fixed(const Eigen::Vector2d& p) {
  return {static_cast<int>(std::lround(p.x() * kScale)),
          static_cast<int>(std::lround(p.y() * kScale))};
}

// A 3D segment drawn through the camera, cut at the near plane.
void DrawWorldLine(cv::Mat& img, const Camera& c, Eigen::Vector3d a, Eigen::Vector3d b,
                   const cv::Scalar& colour, int thickness) {
  const Eigen::Vector3d f = c.Forward();
  const double da = (a - c.eye).dot(f), db = (b - c.eye).dot(f);
  if (da < kNearMm && db < kNearMm) return;
  if (da < kNearMm) a = a + (b - a) * ((kNearMm - da) / (db - da));
  if (db < kNearMm) b = b + (a - b) * ((kNearMm - db) / (da - db));
  const Eigen::Vector2d pa = c.Project(a), pb = c.Project(b);
  if (!pa.allFinite() || !pb.allFinite() || pa.cwiseAbs().maxCoeff() > kMaxDrawPx ||
      pb.cwiseAbs().maxCoeff() > kMaxDrawPx)
    return;
  cv::line(img, Fixed(pa), Fixed(pb), colour, thickness, cv::LINE_AA, kShift);
}

// The ground plane (up = 0) as a grid of round steps around the scene.
void DrawGrid(const ViewerState& state, const Camera& c, cv::Mat& img) {
  Eigen::Vector3d lo, hi;
  state.SceneBox(&lo, &hi);
  if (!lo.allFinite() || !hi.allFinite()) lo.setConstant(-1000.0), hi.setConstant(1000.0);
  const Eigen::Vector3d r = state.camera.RightAxis(), d = state.camera.DepthAxis();
  const double r0 = std::min(lo.dot(r), hi.dot(r)), r1 = std::max(lo.dot(r), hi.dot(r));
  const double d0 = std::min(lo.dot(d), hi.dot(d)), d1 = std::max(lo.dot(d), hi.dot(d));
  const std::vector<double> ticks = plot::NiceTicks(0.0, std::max({r1 - r0, d1 - d0, 1.0}), 8);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 500.0;
  const double a0 = std::floor(r0 / step - 1) * step, a1 = std::ceil(r1 / step + 1) * step;
  const double b0 = std::floor(d0 / step - 1) * step, b1 = std::ceil(d1 / step + 1) * step;
  if ((a1 - a0) / step > kMaxGridLines || (b1 - b0) / step > kMaxGridLines) return;
  // Cell by cell, so that a line running behind the eye loses only its cells there.
  for (double a = a0; a <= a1 + 1e-9 * step; a += step) {
    for (double b = b0; b < b1 - 1e-9 * step; b += step) {
      DrawWorldLine(img, c, a * r + b * d, a * r + (b + step) * d, plot::kLightGrey, 1);
    }
  }
  for (double b = b0; b <= b1 + 1e-9 * step; b += step) {
    for (double a = a0; a < a1 - 1e-9 * step; a += step)
      DrawWorldLine(img, c, a * r + b * d, (a + step) * r + b * d, plot::kLightGrey, 1);
  }
  // The world axes at the origin, one grid step long, the up axis thicker.
  const char* names[] = {"x", "y", "z"};
  const cv::Scalar colours[] = {plot::kVermillion, plot::kBluishGreen, plot::kBlue};
  const Eigen::Vector3d up = state.camera.UpVector();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d tip = step * Eigen::Vector3d::Unit(k);
    const bool is_up = Eigen::Vector3d::Unit(k) == up;
    DrawWorldLine(img, c, Eigen::Vector3d::Zero(), tip, colours[k], is_up ? 2 : 1);
    if ((tip - c.eye).dot(c.Forward()) > kNearMm) {
      const Eigen::Vector2d at = c.Project(tip);
      if (at.allFinite() && at.cwiseAbs().maxCoeff() < kMaxDrawPx)
        plot::DrawText(img, is_up ? std::string(names[k]) + " up" : names[k],
                       {at.x() + 4, at.y() - 4}, 0.45, colours[k], -1);
    }
  }
}

// The selected markers' paths, ticks and ghosts: the plot layer's path view.
Result<cv::Mat> DrawPaths(const ViewerState& state, const Camera& c, const cv::Mat& background) {
  std::vector<plot::PathLayer> layers;
  for (size_t k : state.selection) {
    const MarkerMotions& m = state.Shown()[k];
    plot::PathLayer layer;
    layer.name = m.name;
    for (const Motion& p : m.pieces) layer.pieces.push_back(&p);
    if (layer.pieces.empty()) continue;
    layer.rate_hz = state.document.rate_hz();
    layer.first_time_s = state.document.take().StartTime();
    layer.colour = MarkerColour(k);
    layers.push_back(std::move(layer));
  }
  if (layers.empty()) return background.clone();
  plot::PathViewOptions o;
  o.view.kind = plot::ViewKind::kPerspective;
  o.view.width_px = background.cols;
  o.view.height_px = background.rows;
  o.view.margin_px = std::min(40, (std::min(background.cols, background.rows) - 1) / 2);
  o.view.camera = c;
  o.tick_interval_s = state.options.tick_frames / state.document.rate_hz();
  o.max_ticks = state.options.max_ticks;  // thinned as ViewerState::TickIntervalS says
  o.current_time_s = state.time_s;
  // The range's bars are the viewer's own (DrawRangeBars: along Q's Frenet normal).
  o.edit_range = std::nullopt;
  o.background = background;
  o.title = fmt::format("{} view, {} up", plot::ViewKindName(state.view_kind),
                        state.camera.up == UpAxis::kZ ? "z" : "y");
  Result<plot::PathView> view = plot::DrawPathView(layers, o);
  if (!view.ok()) return view.status();
  return std::move(view->image);
}

// A BVH take's skeleton at the current time: each joint to its parent, through the shown
// (fitted, edited) motions, so a drag moves the bones with the joint.
void DrawSkeleton(const ViewerState& state, const Camera& c, cv::Mat& img) {
  const Take& take = state.document.take();
  if (!take.bvh) return;
  const std::vector<int> parents = plot::BvhParents(take);
  // The marker index of each track (markers()[j] is the j-th marker track), or -1.
  std::vector<int> marker_of(take.tracks.size(), -1);
  int next = 0;
  for (size_t t = 0; t < take.tracks.size(); ++t) {
    if (take.tracks[t].IsMarker()) marker_of[t] = next++;
  }
  for (size_t t = 0; t < parents.size() && t < take.tracks.size(); ++t) {
    const int p = parents[t];
    if (p < 0 || static_cast<size_t>(p) >= take.tracks.size() || marker_of[t] < 0 ||
        marker_of[static_cast<size_t>(p)] < 0)
      continue;
    const Eigen::Vector3d a = state.PositionAt(static_cast<size_t>(marker_of[t]));
    const Eigen::Vector3d b =
        state.PositionAt(static_cast<size_t>(marker_of[static_cast<size_t>(p)]));
    if (a.allFinite() && b.allFinite()) DrawWorldLine(img, c, a, b, plot::kGrey, 2);
  }
}

// Whether a point may be projected and drawn (in front of the near plane, on a sane pixel).
bool Drawable(const Camera& c, const Eigen::Vector3d& p, Eigen::Vector2d* at) {
  if (!p.allFinite() || (p - c.eye).dot(c.Forward()) <= kNearMm) return false;
  *at = c.Project(p);
  return at->allFinite() && at->cwiseAbs().maxCoeff() <= kMaxDrawPx;
}

// A polyline dashed over what is drawn under it: along its length on screen, kDashPx in
// `colour` (kDashWidthPx wide), then kDashPx painted over in `gap_colour` (kFillGapPx wide).
// Nothing is drawn within kBarClearPx of a point of `clear` (where a range bar crosses the
// path: the bars stay on top).
void DrawDashes(cv::Mat& img, const std::vector<Eigen::Vector2d>& line, const cv::Scalar& colour,
                const cv::Scalar& gap_colour, const std::vector<Eigen::Vector2d>& clear) {
  const auto is_clear = [&](const Eigen::Vector2d& p) {
    for (const Eigen::Vector2d& c : clear) {
      if ((p - c).norm() < kBarClearPx) return false;
    }
    return true;
  };
  double along = 0.0;  // screen length walked so far
  for (size_t i = 1; i < line.size(); ++i) {
    const Eigen::Vector2d a = line[i - 1], d = line[i] - a;
    const double len = d.norm();
    double u = 0.0;
    while (u < len) {
      const double phase = std::fmod(along + u, 2.0 * kDashPx);
      const bool on = phase < kDashPx;
      const double step = std::max(std::min(len - u, (on ? kDashPx : 2.0 * kDashPx) - phase), 1e-9);
      const Eigen::Vector2d p = a + d * (u / len), q = a + d * (std::min(len, u + step) / len);
      if (is_clear(p) && is_clear(q))
        cv::line(img, Fixed(p), Fixed(q), on ? colour : gap_colour, on ? kDashWidthPx : kFillGapPx,
                 cv::LINE_8, kShift);
      u += step;
    }
    along += len;
  }
}

// The fit's findings on the selected markers' paths, by the capture's frames (the rule in
// docs/commands.md): each bridged gap's stretch of the shown path, from the sample before it
// to the sample after it, dashed; each removed spike a vermillion cross at its captured
// position with a thin line to the shown P at that frame's time (when a piece covers it).
void DrawFindings(const ViewerState& state, const Camera& c, cv::Mat& img) {
  const Take& take = state.document.take();
  std::vector<const Track*> tracks;
  for (const Track& t : take.tracks) {
    if (t.IsMarker()) tracks.push_back(&t);
  }
  for (size_t k : state.selection) {
    if (k >= state.findings.size() || k >= tracks.size()) continue;
    const MarkerFindings& f = state.findings[k];
    const MarkerMotions& m = state.Shown()[k];
    // The range bars, on the first selected path, stay on top of its dashes.
    std::vector<Eigen::Vector2d> bars;
    const std::optional<TimeRange> range = ShownRange(state);
    const Motion* now = PieceAt(m, state.time_s);
    for (double t : {range ? range->start_s : 0.0, range ? range->end_s : 0.0}) {
      Eigen::Vector2d at;
      if (range && k == state.selection.front() && now && Drawable(c, now->Position(t), &at))
        bars.push_back(at);
    }
    for (const FrameRange& g : f.filled) {
      const double t0 = take.Time(g.first - 1), t1 = take.Time(g.last + 1);
      const Motion* piece = PieceAt(m, 0.5 * (t0 + t1));
      if (piece == nullptr) continue;
      std::vector<Eigen::Vector2d> line;
      for (int i = 0; i <= 64; ++i) {
        const double t =
            std::clamp(t0 + (t1 - t0) * i / 64.0, piece->StartTime(), piece->EndTime());
        Eigen::Vector2d at;
        if (Drawable(c, piece->Position(t), &at)) line.push_back(at);
      }
      DrawDashes(img, line, MarkerColour(k), plot::kWhite, bars);
    }
    for (int64_t row : f.spikes) {
      if (row < 0 || row >= tracks[k]->FrameCount() || !tracks[k]->IsValid(row)) continue;
      Eigen::Vector2d at, on;
      if (!Drawable(c, tracks[k]->positions_mm.row(row).transpose(), &at)) continue;
      if (const Motion* piece = PieceAt(m, take.Time(row));
          piece != nullptr && Drawable(c, piece->Position(take.Time(row)), &on))
        cv::line(img, Fixed(at), Fixed(on), plot::kVermillion, 1, cv::LINE_AA, kShift);
      const Eigen::Vector2d d1(kSpikeCrossPx, kSpikeCrossPx), d2(kSpikeCrossPx, -kSpikeCrossPx);
      cv::line(img, Fixed(at - d1), Fixed(at + d1), plot::kVermillion, 2, cv::LINE_AA, kShift);
      cv::line(img, Fixed(at - d2), Fixed(at + d2), plot::kVermillion, 2, cv::LINE_AA, kShift);
    }
  }
}

// The edit range's green (start) and red (end) bars on each selected path that goes on
// there, along Q's principal normal (range_bars.h), over the paths and their findings.
void DrawRangeBars(const ViewerState& state, const Camera& c, cv::Mat& img) {
  const std::optional<TimeRange> r = ShownRange(state);
  if (!r) return;
  const double ends[2] = {r->start_s, r->end_s};
  const cv::Scalar colours[2] = {plot::kBluishGreen, plot::kVermillion};
  for (size_t k : state.selection) {
    for (int e = 0; e < 2; ++e) {
      const Motion* piece = PieceAt(state.Shown()[k], ends[e]);
      RangeBar bar;
      if (piece == nullptr || !RangeBarAt(*piece, ends[e], c, &bar)) continue;
      if (bar.a.cwiseAbs().maxCoeff() > kMaxDrawPx || bar.b.cwiseAbs().maxCoeff() > kMaxDrawPx)
        continue;
      cv::line(img, Fixed(bar.a), Fixed(bar.b), colours[e], 4, cv::LINE_AA, kShift);
    }
  }
}

// Every marker at the current time, the selection ringed, each named.
void DrawMarkers(const ViewerState& state, const Camera& c, cv::Mat& img) {
  for (size_t k = 0; k < state.Shown().size(); ++k) {
    const Eigen::Vector3d p = state.PositionAt(k);
    if (!p.allFinite() || (p - c.eye).dot(c.Forward()) <= kNearMm) continue;
    const Eigen::Vector2d at = c.Project(p);
    if (!at.allFinite() || at.cwiseAbs().maxCoeff() > kMaxDrawPx) continue;
    if (state.IsSelected(k))
      cv::circle(img, Fixed(at), static_cast<int>(kRingRadiusPx * kScale), plot::kBlack, 2,
                 cv::LINE_AA, kShift);
    cv::circle(img, Fixed(at), static_cast<int>(kMarkerRadiusPx * kScale), MarkerColour(k),
               cv::FILLED, cv::LINE_AA, kShift);
    plot::DrawText(img, state.Shown()[k].name, {at.x() + 11, at.y() - 9}, 0.4, plot::kGrey, -1);
  }
}

}  // namespace

Status DrawScene(const ViewerState& state, const Camera& camera, cv::Mat* scene) {
  cv::Mat background(scene->rows, scene->cols, CV_8UC3, plot::kWhite);
  DrawGrid(state, camera, background);
  Result<cv::Mat> img = DrawPaths(state, camera, background);
  if (!img.ok()) return img.status();
  DrawFindings(state, camera, *img);
  DrawRangeBars(state, camera, *img);
  DrawSkeleton(state, camera, *img);
  DrawMarkers(state, camera, *img);
  img->copyTo(*scene);
  return Status::Ok();
}

}  // namespace mocap::view
