#include "mocap/plot/graph_view.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "mocap/plot/palette.h"

namespace mocap::plot {

GraphView DrawGraphView(const std::vector<GraphSeries>& series, const GraphViewOptions& o) {
  GraphView out;
  out.image = cv::Mat(o.height_px, o.width_px, CV_8UC3, kWhite);
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0, s_max = 0.0, v_max = 0.0;
  for (const GraphSeries& g : series) {
    for (const Motion* m : g.pieces) {
      t0 = std::min(t0, m->StartTime());
      t1 = std::max(t1, m->EndTime());
      s_max = std::max(s_max, m->graph().Distance(m->EndTime()));
      const int n =
          std::max(2, static_cast<int>((m->EndTime() - m->StartTime()) * o.samples_per_s));
      for (int i = 0; i <= n; ++i)
        v_max = std::max(
            v_max, m->graph().Velocity(m->StartTime() + (m->EndTime() - m->StartTime()) * i / n));
    }
  }
  if (!(t1 > t0)) t0 = 0.0, t1 = 1.0;
  const int left = 80, right = 30, top = 60, gap = 80, bottom = 60;
  const int panel_h = (o.height_px - top - gap - bottom) / 2;
  out.distance.area = cv::Rect(left, top, o.width_px - left - right, panel_h);
  out.speed.area = cv::Rect(left, top + panel_h + gap, o.width_px - left - right, panel_h);
  for (Chart* c : {&out.distance, &out.speed}) c->x0 = t0, c->x1 = t1;
  out.distance.y0 = 0.0;
  out.distance.y1 = std::max(1.0, 1.05 * s_max);
  out.speed.y0 = 0.0;
  out.speed.y1 = std::max(1.0, 1.1 * v_max);
  // The range shaded, under everything else.
  if (o.range) {
    for (const Chart* c : {&out.distance, &out.speed}) {
      const cv::Point2d a = c->ToPixel(std::max(t0, o.range->start_s), c->y1),
                        b = c->ToPixel(std::min(t1, o.range->end_s), c->y0);
      cv::rectangle(out.image, cv::Point(static_cast<int>(a.x), static_cast<int>(a.y)),
                    cv::Point(static_cast<int>(b.x), static_cast<int>(b.y)),
                    cv::Scalar(250, 236, 221), cv::FILLED);
    }
  }
  out.distance.DrawAxes(out.image, "time (s)", "S(t): distance along the path (mm)", o.title);
  out.speed.DrawAxes(out.image, "time (s)", "V(t) = S'(t): speed (mm/s)", "");
  for (int pass = 0; pass < 2; ++pass) {
    for (const GraphSeries& g : series) {
      if (g.before != (pass == 0)) continue;
      for (const Motion* m : g.pieces) {
        const int n =
            std::max(2, static_cast<int>((m->EndTime() - m->StartTime()) * o.samples_per_s));
        std::vector<cv::Point2d> s_line, v_line;
        MotionGraph::Cursor cursor;
        for (int i = 0; i <= n; ++i) {
          const double t = m->StartTime() + (m->EndTime() - m->StartTime()) * i / n;
          s_line.push_back(out.distance.ToPixel(t, m->graph().Distance(t, &cursor)));
          v_line.push_back(out.speed.ToPixel(t, m->graph().Velocity(t)));
        }
        const cv::Scalar colour = g.before ? kGrey : g.colour;
        DrawPolyline(out.image, s_line, colour, g.before ? 1 : 2);
        DrawPolyline(out.image, v_line, colour, g.before ? 1 : 2);
      }
    }
  }
  if (std::isfinite(o.edited_time_s)) {
    for (const Chart* c : {&out.distance, &out.speed}) {
      DrawPolyline(out.image,
                   {c->ToPixel(o.edited_time_s, c->y0), c->ToPixel(o.edited_time_s, c->y1)},
                   kReddishPurple, 1);
    }
  }
  // Legend: above the S panel, right-aligned, outside the plot area.
  double x = o.width_px - right - 110.0 * static_cast<double>(series.size());
  for (const GraphSeries& g : series) {
    const double y = top - 8.0;
    DrawPolyline(out.image, {{x, y - 4}, {x + 18, y - 4}}, g.before ? kGrey : g.colour, 2);
    DrawText(out.image, g.name, {x + 24, y}, 0.4, kBlack, -1);
    x += 110.0;
  }
  return out;
}

}  // namespace mocap::plot
