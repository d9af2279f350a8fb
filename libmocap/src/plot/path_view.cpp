#include "mocap/plot/path_view.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mocap/motion/resample.h"
#include "mocap/plot/chart.h"
#include "mocap/plot/palette.h"
#include "option_checks.h"

namespace mocap::plot {
namespace {

constexpr int kShift = 4;
constexpr double kScale = 1 << kShift;

cv::Point Fixed(const Eigen::Vector2d& p) {
  return {static_cast<int>(std::lround(p.x() * kScale)),
          static_cast<int>(std::lround(p.y() * kScale))};
}
cv::Point2d ToCv(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

cv::Scalar Lighter(const cv::Scalar& c, double amount) {
  return {c[0] + (255 - c[0]) * amount, c[1] + (255 - c[1]) * amount, c[2] + (255 - c[2]) * amount};
}

double DrawRate(const PathLayer& layer) { return layer.rate_hz > 0.0 ? layer.rate_hz : 120.0; }

// The motion's pieces at time t, or nullptr.
const Motion* PieceAt(const PathLayer& layer, double t) {
  for (const Motion* m : layer.pieces) {
    if (t >= m->StartTime() - 1e-9 && t <= m->EndTime() + 1e-9) return m;
  }
  return nullptr;
}

// A bar (or tick) across the path at time t: centred on P(t), perpendicular on screen to
// the direction of motion there.
bool Across(const View& view, const Motion& m, double t, double length_px, Eigen::Vector2d* a,
            Eigen::Vector2d* b) {
  const Eigen::Vector3d p = m.Position(t);
  Eigen::Vector3d v = m.Velocity(t);
  if (!(v.norm() > 1e-9)) {
    const double dt = 1e-3 * std::max(1e-3, m.EndTime() - m.StartTime());
    v = m.Position(std::min(m.EndTime(), t + dt)) - m.Position(std::max(m.StartTime(), t - dt));
  }
  const Eigen::Vector2d dir = view.ScreenDirection(p, 1e-3 * view.MmPerPixel() * v.normalized());
  const Eigen::Vector2d c = view.Project(p);
  if (dir.isZero() || !dir.allFinite() || !c.allFinite()) return false;  // unseen
  const Eigen::Vector2d n(-dir.y(), dir.x());
  *a = c - 0.5 * length_px * n;
  *b = c + 0.5 * length_px * n;
  return true;
}

// The most ghosts a layer may have (ghost_span_s / ghost_interval_s): their count is an int.
constexpr double kMaxGhosts = 1e6;

// The scene: the control points of every path (they bound the curves) and the samples.
struct SceneBox {
  Eigen::Vector3d lo, hi;
};

SceneBox BoxOf(const std::vector<PathLayer>& layers) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const PathLayer& layer : layers) {
    for (const Motion* m : layer.pieces) {
      for (const Bezier3& seg : m->path().curve().segments()) {
        for (const Eigen::Vector3d& b : seg.b) lo = lo.cwiseMin(b), hi = hi.cwiseMax(b);
      }
    }
    if (layer.samples != nullptr) {
      for (int64_t i = 0; i < layer.samples->FrameCount(); ++i) {
        if (!layer.samples->IsValid(i)) continue;
        const Eigen::Vector3d p = layer.samples->positions_mm.row(i).transpose();
        lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
      }
    }
  }
  return {lo, hi};
}

// What every step draws with: the layers and options as given, the picture and its view.
struct Canvas {
  const std::vector<PathLayer>& layers;
  const PathViewOptions& o;
  cv::Mat& img;
  const View& view;
};

// The orthographic views get axes; the perspective one a title and an axis triad.
void DrawFrame(const Canvas& canvas, const SceneBox& scene) {
  const PathViewOptions& o = canvas.o;
  const View& view = canvas.view;
  cv::Mat& img = canvas.img;
  const int m = o.view.margin_px;
  if (o.view.kind != ViewKind::kPerspective) {
    Chart chart;
    chart.area = cv::Rect(m, m, o.view.width_px - 2 * m, o.view.height_px - 2 * m);
    chart.x0 = view.HorizontalValue(m);
    chart.x1 = view.HorizontalValue(o.view.width_px - m);
    chart.y0 = view.VerticalValue(o.view.height_px - m);
    chart.y1 = view.VerticalValue(m);
    chart.DrawAxes(img, view.HorizontalAxis(), view.VerticalAxis(),
                   o.title + " (" + ViewKindName(o.view.kind) + " view)");
  } else {
    DrawText(img, o.view.camera ? o.title : o.title + " (perspective view)",
             {0.5 * o.view.width_px, 0.6 * m}, 0.55, kBlack, 0);
    // An axis triad in the lower left corner.
    const Eigen::Vector3d c = 0.5 * (scene.lo + scene.hi);
    const Eigen::Vector2d origin(m, o.view.height_px - m);
    const char* names[] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector2d d =
          view.ScreenDirection(c, Eigen::Vector3d::Unit(a) * view.MmPerPixel());
      const Eigen::Vector2d tip = origin + 30.0 * d;
      cv::line(img, Fixed(origin), Fixed(tip), kBlack, 1, cv::LINE_AA, kShift);
      DrawText(img, names[a], ToCv(tip + 8.0 * d + Eigen::Vector2d(-3, 4)), 0.4, kBlack, -1);
    }
  }
}

// Samples as small dots, lighter than their path, under everything.
void DrawSamples(const Canvas& canvas) {
  for (const PathLayer& layer : canvas.layers) {
    if (layer.samples == nullptr || layer.before) continue;
    const cv::Scalar dot = Lighter(layer.colour, 0.55);
    for (int64_t i = 0; i < layer.samples->FrameCount(); ++i) {
      if (!layer.samples->IsValid(i)) continue;
      const Eigen::Vector2d at =
          canvas.view.Project(layer.samples->positions_mm.row(i).transpose());
      if (!at.allFinite()) continue;  // behind a viewer's eye
      cv::circle(canvas.img, Fixed(at), static_cast<int>(1.5 * kScale), dot, cv::FILLED,
                 cv::LINE_AA, kShift);
    }
  }
}

// A layer's path, piece by piece, at twice its rate.
void DrawPath(const Canvas& canvas, const PathLayer& layer) {
  const cv::Scalar colour = layer.before ? kGrey : layer.colour;
  for (const Motion* piece : layer.pieces) {
    const FrameTimes frames =
        FrameTimesWithin(piece->StartTime(), piece->EndTime(), 2.0 * DrawRate(layer));
    const Eigen::MatrixX3d p = Resample(*piece, frames);
    std::vector<cv::Point2d> line;
    line.reserve(static_cast<size_t>(p.rows()));
    for (Eigen::Index i = 0; i < p.rows(); ++i)
      line.push_back(ToCv(canvas.view.Project(p.row(i).transpose())));
    DrawPolyline(canvas.img, line, colour, 2);
  }
}

// Filled gaps drawn over the path.
void DrawFills(const Canvas& canvas, const PathLayer& layer) {
  for (const FrameRange& g : layer.filled) {
    const double t0 = layer.first_time_s + static_cast<double>(g.first - 1) / DrawRate(layer);
    const double t1 = layer.first_time_s + static_cast<double>(g.last + 1) / DrawRate(layer);
    const Motion* piece = PieceAt(layer, 0.5 * (t0 + t1));
    if (piece == nullptr) continue;
    std::vector<cv::Point2d> line;
    for (int k = 0; k <= 32; ++k) {
      const double t = std::clamp(t0 + (t1 - t0) * k / 32.0, piece->StartTime(), piece->EndTime());
      line.push_back(ToCv(canvas.view.Project(piece->Position(t))));
    }
    DrawPolyline(canvas.img, line, kOrange, 4);
  }
}

// Ticks at equal time steps, across the path on screen. Returns the interval used.
double DrawTicks(const Canvas& canvas, const PathLayer& layer) {
  const PathViewOptions& o = canvas.o;
  const View& view = canvas.view;
  const double start = layer.pieces.front()->StartTime(), end = layer.pieces.back()->EndTime();
  double interval = o.tick_interval_s ? *o.tick_interval_s : 1.0 / DrawRate(layer);
  const double count = (end - start) / interval;
  if (count > o.max_ticks) interval *= std::ceil(count / o.max_ticks);
  const double base = layer.first_time_s;
  Eigen::Vector2d last(std::nan(""), std::nan(""));
  for (double k = std::ceil((start - base) / interval - 1e-9);; k += 1.0) {
    const double t = base + k * interval;
    if (t > end + 1e-9) break;
    const Motion* piece = PieceAt(layer, t);
    if (piece == nullptr) continue;
    // Where the object stands still the ticks would pile into a blot: one is enough.
    const Eigen::Vector2d at = view.Project(piece->Position(t));
    if ((at - last).norm() < 1.5) continue;
    Eigen::Vector2d a, b;
    if (Across(view, *piece, t, o.tick_length_px, &a, &b)) {
      cv::line(canvas.img, Fixed(a), Fixed(b), kBlack, 1, cv::LINE_AA, kShift);
      last = at;
    }
  }
  return interval;
}

// Removed spikes: crosses at the samples.
void DrawSpikes(const Canvas& canvas, const PathLayer& layer) {
  if (layer.samples == nullptr) return;
  for (int64_t row : layer.outliers) {
    if (row < 0 || row >= layer.samples->FrameCount() || !layer.samples->IsValid(row)) continue;
    const Eigen::Vector2d c = canvas.view.Project(layer.samples->positions_mm.row(row).transpose());
    if (!c.allFinite()) continue;
    const Eigen::Vector2d d1(5, 5), d2(5, -5);
    cv::line(canvas.img, Fixed(c - d1), Fixed(c + d1), kVermillion, 2, cv::LINE_AA, kShift);
    cv::line(canvas.img, Fixed(c - d2), Fixed(c + d2), kVermillion, 2, cv::LINE_AA, kShift);
  }
}

// Ghosts: the object at earlier times, fading with the time since.
void DrawGhosts(const Canvas& canvas) {
  const PathViewOptions& o = canvas.o;
  cv::Mat& img = canvas.img;
  if (!(std::isfinite(o.current_time_s) && o.ghost_interval_s > 0.0 && o.ghost_span_s > 0.0))
    return;
  for (const PathLayer& layer : canvas.layers) {
    if (layer.before) continue;
    for (int j = static_cast<int>(std::floor(o.ghost_span_s / o.ghost_interval_s)); j >= 0; --j) {
      const double t = o.current_time_s - j * o.ghost_interval_s;
      const double alpha = 1.0 - (o.current_time_s - t) / o.ghost_span_s;
      const Motion* piece = PieceAt(layer, t);
      if (piece == nullptr || alpha <= 0.0) continue;
      const Eigen::Vector2d c = canvas.view.Project(piece->Position(t));
      if (!c.allFinite()) continue;
      const int r = static_cast<int>(std::ceil(o.ghost_radius_px)) + 2;
      const cv::Rect box =
          cv::Rect(static_cast<int>(c.x()) - r, static_cast<int>(c.y()) - r, 2 * r + 1, 2 * r + 1) &
          cv::Rect(0, 0, img.cols, img.rows);
      if (box.empty()) continue;
      cv::Mat roi = img(box), drawn = roi.clone();
      cv::circle(drawn, Fixed(c - Eigen::Vector2d(box.x, box.y)),
                 static_cast<int>(o.ghost_radius_px * kScale), layer.colour, cv::FILLED,
                 cv::LINE_AA, kShift);
      cv::addWeighted(drawn, alpha, roi, 1.0 - alpha, 0.0, roi);
    }
  }
}

// The edit's range: green at its start, red at its end.
void DrawRangeBars(const Canvas& canvas) {
  const PathViewOptions& o = canvas.o;
  if (!o.edit_range) return;
  for (const PathLayer& layer : canvas.layers) {
    if (layer.before) continue;
    const double ends[2] = {o.edit_range->start_s, o.edit_range->end_s};
    const cv::Scalar colours[2] = {kBluishGreen, kVermillion};
    for (int e = 0; e < 2; ++e) {
      const Motion* piece = PieceAt(layer, ends[e]);
      Eigen::Vector2d a, b;
      if (piece != nullptr && Across(canvas.view, *piece, ends[e], o.range_bar_length_px, &a, &b)) {
        cv::line(canvas.img, Fixed(a), Fixed(b), colours[e], 4, cv::LINE_AA, kShift);
      }
    }
    break;
  }
}

// Legend.
void DrawLegend(const Canvas& canvas) {
  const ViewOptions& v = canvas.o.view;
  const int m = v.margin_px;
  int row = 0;
  for (const PathLayer& layer : canvas.layers) {
    if (row >= 12) break;
    const double y = m + 16.0 + 16.0 * row++;
    const double x = v.width_px - m - 150.0;
    cv::line(canvas.img, Fixed({x, y - 4}), Fixed({x + 18, y - 4}),
             layer.before ? kGrey : layer.colour, 2, cv::LINE_AA, kShift);
    DrawText(canvas.img, layer.name + (layer.before ? " (before)" : ""), {x + 24, y}, 0.4, kBlack,
             -1);
  }
}

}  // namespace

Status PathViewOptions::Validate() const {
  using namespace internal;
  return FirstError({
      Within("PathViewOptions::view", view.Validate()),
      tick_interval_s
          ? CheckPositive("PathViewOptions::tick_interval_s", *tick_interval_s,
                          std::numeric_limits<double>::max(), "every frame of the layer's rate")
          : Status::Ok(),
      CheckInt("PathViewOptions::max_ticks", max_ticks, 1, std::numeric_limits<int>::max()),
      CheckLengthPx("PathViewOptions::tick_length_px", tick_length_px),
      CheckNonNegative("PathViewOptions::ghost_interval_s", ghost_interval_s),
      CheckNonNegative("PathViewOptions::ghost_span_s", ghost_span_s),
      ghost_interval_s > 0.0 && ghost_span_s / ghost_interval_s > kMaxGhosts
          ? Refused("PathViewOptions::ghost_interval_s",
                    "at least ghost_span_s / " + NumberText(kMaxGhosts) + " (" +
                        NumberText(ghost_span_s / kMaxGhosts) + ": at most " +
                        NumberText(kMaxGhosts) + " ghosts)",
                    NumberText(ghost_interval_s))
          : Status::Ok(),
      CheckLengthPx("PathViewOptions::ghost_radius_px", ghost_radius_px),
      CheckRange("PathViewOptions::edit_range", edit_range),
      CheckLengthPx("PathViewOptions::range_bar_length_px", range_bar_length_px),
      background.empty() || (background.type() == CV_8UC3 && background.cols == view.width_px &&
                             background.rows == view.height_px)
          ? Status::Ok()
          : Refused("PathViewOptions::background", "empty or 8-bit BGR of the view's size",
                    std::to_string(background.cols) + " x " + std::to_string(background.rows) +
                        " px of type " + std::to_string(background.type())),
  });
}

Result<PathView> DrawPathView(const std::vector<PathLayer>& layers, const PathViewOptions& o) {
  if (Status s = o.Validate(); !s.ok()) return s;
  const SceneBox scene = BoxOf(layers);
  PathView out{o.background.empty() ? cv::Mat(o.view.height_px, o.view.width_px, CV_8UC3, kWhite)
                                    : o.background.clone(),
               View::Fit(o.view, scene.lo, scene.hi), 0.0};
  const Canvas canvas{layers, o, out.image, out.view};
  DrawFrame(canvas, scene);
  DrawSamples(canvas);
  // Paths: earlier states first, underneath.
  for (int pass = 0; pass < 2; ++pass) {
    for (const PathLayer& layer : layers) {
      if (layer.before != (pass == 0)) continue;
      DrawPath(canvas, layer);
      if (!layer.before) DrawFills(canvas, layer);
    }
  }
  for (const PathLayer& layer : layers) {
    if (layer.before || layer.pieces.empty()) continue;
    out.tick_interval_s = DrawTicks(canvas, layer);
    DrawSpikes(canvas, layer);
  }
  DrawGhosts(canvas);
  DrawRangeBars(canvas);
  DrawLegend(canvas);
  return out;
}

}  // namespace mocap::plot
