#include "mocap/plot/graph_view.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mocap/plot/palette.h"
#include "option_checks.h"

namespace mocap::plot {
namespace {

// Margins around the two panels and the gap between them (px).
constexpr int kLeft = 80, kRight = 30, kTop = 60, kGap = 80, kBottom = 60;
constexpr double kMaxSamplesPerS = 1e4;

// The intervals a piece's curves are drawn with: samples_per_s over its time, but at most
// 256 per pixel of the picture's width, so that a take's seconds (a frame every 1000 s
// makes a 1000-frame take 1e6 s long) cannot size the work beyond what the picture shows;
// at the defaults the cap is past 17 minutes of motion in one piece.
int Intervals(const Motion& m, const GraphViewOptions& o) {
  const double by_time = (m.EndTime() - m.StartTime()) * o.samples_per_s;
  const double cap = 256.0 * o.width_px;
  return static_cast<int>(std::clamp(std::isfinite(by_time) ? by_time : cap, 2.0, cap));
}

// What the panels must show: the time every piece covers, the largest S and the largest V.
struct Extent {
  double t0, t1, s_max, v_max;
};

Extent ExtentOf(const std::vector<GraphSeries>& series, const GraphViewOptions& o) {
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0, s_max = 0.0, v_max = 0.0;
  for (const GraphSeries& g : series) {
    for (const Motion* m : g.pieces) {
      t0 = std::min(t0, m->StartTime());
      t1 = std::max(t1, m->EndTime());
      s_max = std::max(s_max, m->graph().Distance(m->EndTime()));
      const int n = Intervals(*m, o);
      for (int i = 0; i <= n; ++i)
        v_max = std::max(
            v_max, m->graph().Velocity(m->StartTime() + (m->EndTime() - m->StartTime()) * i / n));
    }
  }
  if (!(t1 > t0)) t0 = 0.0, t1 = 1.0;
  return {t0, t1, s_max, v_max};
}

// The S panel above the V panel, both over the same time.
void PlacePanels(const Extent& e, const GraphViewOptions& o, GraphView* out) {
  const int panel_h = (o.height_px - kTop - kGap - kBottom) / 2;
  out->distance.area = cv::Rect(kLeft, kTop, o.width_px - kLeft - kRight, panel_h);
  out->speed.area = cv::Rect(kLeft, kTop + panel_h + kGap, o.width_px - kLeft - kRight, panel_h);
  for (Chart* c : {&out->distance, &out->speed}) c->x0 = e.t0, c->x1 = e.t1;
  out->distance.y0 = 0.0;
  out->distance.y1 = std::max(1.0, 1.05 * e.s_max);
  out->speed.y0 = 0.0;
  out->speed.y1 = std::max(1.0, 1.1 * e.v_max);
}

// The range shaded, under everything else.
void ShadeRange(const Extent& e, const GraphViewOptions& o, GraphView* out) {
  if (!o.range) return;
  for (const Chart* c : {&out->distance, &out->speed}) {
    const cv::Point2d a = c->ToPixel(std::max(e.t0, o.range->start_s), c->y1),
                      b = c->ToPixel(std::min(e.t1, o.range->end_s), c->y0);
    cv::rectangle(out->image, cv::Point(static_cast<int>(a.x), static_cast<int>(a.y)),
                  cv::Point(static_cast<int>(b.x), static_cast<int>(b.y)),
                  cv::Scalar(250, 236, 221), cv::FILLED);
  }
}

// S(t) and V(t) of every piece, the earlier states first, underneath.
void DrawCurves(const std::vector<GraphSeries>& series, const GraphViewOptions& o, GraphView* out) {
  for (int pass = 0; pass < 2; ++pass) {
    for (const GraphSeries& g : series) {
      if (g.before != (pass == 0)) continue;
      for (const Motion* m : g.pieces) {
        const int n = Intervals(*m, o);
        std::vector<cv::Point2d> s_line, v_line;
        MotionGraph::Cursor cursor;
        for (int i = 0; i <= n; ++i) {
          const double t = m->StartTime() + (m->EndTime() - m->StartTime()) * i / n;
          s_line.push_back(out->distance.ToPixel(t, m->graph().Distance(t, &cursor)));
          v_line.push_back(out->speed.ToPixel(t, m->graph().Velocity(t)));
        }
        const cv::Scalar colour = g.before ? kGrey : g.colour;
        DrawPolyline(out->image, s_line, colour, g.before ? 1 : 2);
        DrawPolyline(out->image, v_line, colour, g.before ? 1 : 2);
      }
    }
  }
}

// The edited time: a line across both panels.
void DrawEditedTime(const GraphViewOptions& o, GraphView* out) {
  if (!std::isfinite(o.edited_time_s)) return;
  for (const Chart* c : {&out->distance, &out->speed}) {
    DrawPolyline(out->image,
                 {c->ToPixel(o.edited_time_s, c->y0), c->ToPixel(o.edited_time_s, c->y1)},
                 kReddishPurple, 1);
  }
}

// Legend: above the S panel, right-aligned, outside the plot area.
void DrawLegend(const std::vector<GraphSeries>& series, const GraphViewOptions& o, GraphView* out) {
  double x = o.width_px - kRight - 110.0 * static_cast<double>(series.size());
  for (const GraphSeries& g : series) {
    const double y = kTop - 8.0;
    DrawPolyline(out->image, {{x, y - 4}, {x + 18, y - 4}}, g.before ? kGrey : g.colour, 2);
    DrawText(out->image, g.name, {x + 24, y}, 0.4, kBlack, -1);
    x += 110.0;
  }
}

}  // namespace

Status GraphViewOptions::Validate() const {
  using namespace internal;
  return FirstError({
      CheckInt("GraphViewOptions::width_px", width_px, kLeft + kRight + 1, kMaxPictureSidePx),
      CheckInt("GraphViewOptions::height_px", height_px, kTop + kGap + kBottom + 2,
               kMaxPictureSidePx),
      CheckPositive("GraphViewOptions::samples_per_s", samples_per_s, kMaxSamplesPerS),
      CheckRange("GraphViewOptions::range", range),
  });
}

Result<GraphView> DrawGraphView(const std::vector<GraphSeries>& series, const GraphViewOptions& o) {
  if (Status s = o.Validate(); !s.ok()) return s;
  GraphView out;
  out.image = cv::Mat(o.height_px, o.width_px, CV_8UC3, kWhite);
  const Extent extent = ExtentOf(series, o);
  PlacePanels(extent, o, &out);
  ShadeRange(extent, o, &out);
  out.distance.DrawAxes(out.image, "time (s)", "S(t): distance along the path (mm)", o.title);
  out.speed.DrawAxes(out.image, "time (s)", "V(t) = S'(t): speed (mm/s)", "");
  DrawCurves(series, o, &out);
  DrawEditedTime(o, &out);
  DrawLegend(series, o, &out);
  return out;
}

}  // namespace mocap::plot
