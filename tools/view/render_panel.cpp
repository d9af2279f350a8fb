// The status line and the timeline panel: the warnings' marks and the gap strip, the first
// selected marker's S(t) and V(t) side by side (the plot layer's charts), the edit range
// shaded, the playhead.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "drags.h"
#include "fit_findings.h"
#include "mocap/plot/chart.h"
#include "mocap/plot/gap_map.h"
#include "mocap/plot/palette.h"
#include "renderer.h"

namespace mocap::view {
namespace {

// Around each chart: room for the tick values and labels (px).
constexpr int kLeft = 70, kRight = 20, kTop = 30, kBottom = 48, kBetween = 90;
// Above the charts: the warnings' marks, then the gap strip of every marker's captured
// samples (valid, gap, filled, spike).
constexpr int kMarksTop = 2, kMarksPx = 8, kMarkHalfPx = 4;
constexpr int kStripTop = kMarksTop + kMarksPx + 1, kStripPx = 20;
const cv::Scalar kStatusBackground(240, 240, 240);
const cv::Scalar kRangeShade(250, 236, 221);  // as the graph view shades it

std::string SelectionText(const ViewerState& s) {
  if (s.selection.empty()) return "nothing selected";
  std::string text = s.Shown()[s.selection.front()].name;
  if (s.selection.size() > 1) text += fmt::format(" +{}", s.selection.size() - 1);
  return text;
}

// The time the panel spans: the take, and any motion that now ends later.
void TimeSpan(const ViewerState& s, double* t0, double* t1) {
  const Take& take = s.document.take();
  *t0 = take.StartTime();
  *t1 = std::max(take.EndTime() + s.document.duration_change_s(), *t0 + 1.0 / s.document.rate_hz());
  for (const MarkerMotions& m : s.Shown()) {
    for (const Motion& p : m.pieces) *t1 = std::max(*t1, p.EndTime());
  }
}

// Samples of a piece for the charts: twice the take's rate, or twice per pixel column of
// the chart if that is fewer (a long take draws as fast as a short one).
int CurveIntervals(const Motion& p, const plot::Chart& c, double rate_hz) {
  const double span = p.EndTime() - p.StartTime();
  const double per_s = std::min(2.0 * rate_hz, 2.0 * c.area.width / std::max(1e-9, c.x1 - c.x0));
  return std::max(2, static_cast<int>(span * per_s));
}

// S and V of one marker's pieces.
void DrawCurves(const MarkerMotions& m, const cv::Scalar& colour, const RenderedFrame& f,
                cv::Mat& img, double rate_hz) {
  for (const Motion& p : m.pieces) {
    const int n = CurveIntervals(p, f.distance, rate_hz);
    std::vector<cv::Point2d> s_line, v_line;
    MotionGraph::Cursor cursor;
    for (int i = 0; i <= n; ++i) {
      const double t = p.StartTime() + (p.EndTime() - p.StartTime()) * i / n;
      s_line.push_back(f.distance.ToPixel(t, p.graph().Distance(t, &cursor)));
      v_line.push_back(f.speed.ToPixel(t, p.graph().Velocity(t)));
    }
    plot::DrawPolyline(img, s_line, colour, 2);
    plot::DrawPolyline(img, v_line, colour, 2);
  }
}

// The charts' value ranges from the marker's largest S and V (at the samples drawn).
void ScaleCharts(const MarkerMotions* m, double rate_hz, plot::Chart* distance,
                 plot::Chart* speed) {
  double s_max = 0.0, v_max = 0.0;
  for (const Motion& p : m ? m->pieces : std::vector<Motion>{}) {
    s_max = std::max(s_max, p.graph().Distance(p.EndTime()));
    const int n = CurveIntervals(p, *speed, rate_hz);
    for (int i = 0; i <= n; ++i)
      v_max = std::max(v_max,
                       p.graph().Velocity(p.StartTime() + (p.EndTime() - p.StartTime()) * i / n));
  }
  distance->y0 = speed->y0 = 0.0;
  distance->y1 = std::max(1.0, 1.05 * s_max);
  speed->y1 = std::max(1.0, 1.1 * v_max);
}

// Which state a pixel column shows when its frames differ: the rarest, as the gap map
// shows it (a spike over a fill over a gap over valid samples).
int Rarity(plot::CellState c) {
  switch (c) {
    case plot::CellState::kValid:
      return 0;
    case plot::CellState::kGap:
      return 1;
    case plot::CellState::kFilled:
    case plot::CellState::kFilledRigid:
      return 2;
    case plot::CellState::kOutlier:
      return 3;
  }
  return 0;
}

// The gap strip over one chart's time axis: a band per marker (markers sharing a pixel row
// when there are more than rows), each pixel column showing the rarest state of the
// capture's frames it covers (FindingCells: valid, gap, filled by the fit, spike), in the
// gap map's colours. The columns are the capture's frames at their own times, whatever the
// edits did to the motions' timing.
void DrawGapStrip(const ViewerState& s, const plot::Chart& c, int top_px, cv::Mat& img) {
  const Take& take = s.document.take();
  std::vector<std::vector<plot::CellState>> cells;
  for (const Track& t : take.tracks) {
    if (!t.IsMarker()) continue;
    const size_t k = cells.size();
    cells.push_back(FindingCells(t, k < s.findings.size() ? s.findings[k] : MarkerFindings{}));
  }
  if (cells.empty() || take.FrameCount() == 0) return;
  const int64_t frames = take.FrameCount();
  const auto frame_at = [&](double x) {  // the row of the take at a pixel column's left edge
    const double t = c.x0 + (x - c.area.x) / c.area.width * (c.x1 - c.x0);
    return static_cast<int64_t>(std::floor(t * take.frame_rate_hz + 1e-6)) - take.first_frame;
  };
  const int n = static_cast<int>(cells.size());
  for (int y = 0; y < kStripPx; ++y) {
    const int k0 = y * n / kStripPx, k1 = std::max(k0 + 1, (y + 1) * n / kStripPx);
    for (int x = c.area.x; x < c.area.x + c.area.width; ++x) {
      const int64_t f0 = std::max<int64_t>(0, frame_at(x)),
                    f1 = std::min<int64_t>(frames, std::max(frame_at(x + 1), f0 + 1));
      if (f0 >= frames) break;
      plot::CellState shown = plot::CellState::kValid;
      constexpr int kRarest = 3;  // a spike: nothing can show over it
      for (int k = k0; k < k1 && Rarity(shown) < kRarest; ++k) {
        for (int64_t f = f0; f < f1 && Rarity(shown) < kRarest; ++f) {
          const plot::CellState cell = cells[static_cast<size_t>(k)][static_cast<size_t>(f)];
          if (Rarity(cell) > Rarity(shown)) shown = cell;
        }
      }
      const cv::Scalar colour = plot::CellColour(shown);
      img.at<cv::Vec3b>(top_px + y, x) =
          cv::Vec3b(static_cast<uchar>(colour[0]), static_cast<uchar>(colour[1]),
                    static_cast<uchar>(colour[2]));
    }
  }
}

// The samples chosen for removal (alt-drag): their frames shaded sky blue across both
// charts, and outlined over the gap strip.
void DrawSampleSpan(const ViewerState& s, const RenderedFrame& f, int strip_top, cv::Mat& img) {
  if (!s.sample_span) return;
  const double t0 = s.TimeOfFrame(s.sample_span->first) - 0.5 / s.document.rate_hz();
  const double t1 = s.TimeOfFrame(s.sample_span->last) + 0.5 / s.document.rate_hz();
  for (const plot::Chart* c : {&f.distance, &f.speed}) {
    const int x0 = std::max(c->area.x, static_cast<int>(std::floor(c->ToPixel(t0, 0).x)));
    const int x1 = std::min(c->area.x + c->area.width - 1,
                            std::max(x0, static_cast<int>(std::ceil(c->ToPixel(t1, 0).x))));
    if (x1 < c->area.x || x0 >= c->area.x + c->area.width) continue;
    cv::Mat band = img(cv::Rect(x0, c->area.y, x1 - x0 + 1, c->area.height));
    cv::Mat tint(band.size(), band.type(), plot::kSkyBlue);
    cv::addWeighted(band, 0.65, tint, 0.35, 0.0, band);
    cv::rectangle(img, cv::Point(x0, strip_top - 2), cv::Point(x1, strip_top + kStripPx + 1),
                  plot::kBlue, 1, cv::LINE_8);
  }
}

cv::Scalar WarningColour(WarningKind kind) {
  switch (kind) {
    case WarningKind::kSpike:
      return plot::CellColour(plot::CellState::kOutlier);
    case WarningKind::kFill:
      return plot::CellColour(plot::CellState::kFilled);
    case WarningKind::kLongGap:
      return plot::CellColour(plot::CellState::kGap);
  }
  return plot::kGrey;
}

// The warnings over one chart's time axis: a small triangle pointing down at the gap strip
// at each warning's frame, in its kind's strip colour; the long gaps first and the spikes
// last, so that the rarest stays on top where they crowd.
void DrawWarningMarks(const ViewerState& s, const plot::Chart& c, int top_px, cv::Mat& img) {
  for (WarningKind kind : {WarningKind::kLongGap, WarningKind::kFill, WarningKind::kSpike}) {
    for (const Warning& w : s.warnings) {
      if (w.kind != kind) continue;
      const int x = WarningColumnPx(s, c, w);
      if (x < c.area.x || x >= c.area.x + c.area.width) continue;
      const std::vector<cv::Point> triangle = {
          {x - kMarkHalfPx, top_px}, {x + kMarkHalfPx, top_px}, {x, top_px + kMarksPx - 1}};
      cv::fillConvexPoly(img, triangle, WarningColour(kind), cv::LINE_8);
    }
  }
}

}  // namespace

int WarningColumnPx(const ViewerState& s, const plot::Chart& c, const Warning& w) {
  return static_cast<int>(std::lround(c.ToPixel(s.TimeOfFrame(w.frame), c.y0).x));
}

int WarningMarksRowPx(const ViewerState& s) {
  return LayoutOf(s.options).timeline_top_px + kMarksTop + 1;
}

int GapStripRowPx(const ViewerState& s, size_t marker) {
  const int n = static_cast<int>(s.document.markers().size());
  const int y =
      static_cast<int>((2 * static_cast<int>(marker) + 1) * kStripPx / (2 * std::max(1, n)));
  return LayoutOf(s.options).timeline_top_px + kStripTop + y;
}

void DrawStatusLine(const ViewerState& s, cv::Mat* strip) {
  strip->setTo(kStatusBackground);
  std::string text =
      fmt::format("{} | {} | t {:.3f} s, frame {} | keep {}, {} | range +-{:.2f} s | edits {}/{}",
                  ToolName(s.tool), SelectionText(s), s.time_s, s.FileFrame(),
                  s.keep == Keep::kDuration ? "duration" : "velocity",
                  s.continuity == Continuity::kC1 ? "C1" : "C2", s.options.range_half_width_s,
                  s.document.applied_count(), s.document.edit_count());
  if (s.sample_span) {
    const int64_t base = s.document.take().frame_number_base;
    text += fmt::format(" | chosen frames {}-{} (x removes)", s.sample_span->first + base,
                        s.sample_span->last + base);
  }
  if (!s.last_value.empty()) text += " | " + s.last_value;
  if (!s.message.empty()) text += " | " + s.message;
  const double y = 0.5 * strip->rows + 5;
  plot::DrawText(*strip, text, {8, y}, 0.42, plot::kBlack, -1);
  if (!s.last_refusal.empty()) {
    int baseline = 0;
    const int used = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.42, 1, &baseline).width;
    plot::DrawText(*strip, " | " + s.last_refusal, {8.0 + used, y}, 0.42, plot::kVermillion, -1);
  }
}

void PlaceTimelineCharts(const ViewerState& s, plot::Chart* distance, plot::Chart* speed) {
  const FrameLayout layout = LayoutOf(s.options);
  const int w = s.options.width_px, top_px = layout.timeline_top_px;
  const int chart_w = (w - kLeft - kBetween - kRight) / 2;
  const int charts_top = top_px + kStripTop + kStripPx + kTop;
  const int chart_h = layout.timeline_height_px - kStripTop - kStripPx - kTop - kBottom;
  distance->area = cv::Rect(kLeft, charts_top, chart_w, chart_h);
  speed->area = cv::Rect(kLeft + chart_w + kBetween, charts_top, chart_w, chart_h);
  TimeSpan(s, &distance->x0, &distance->x1);
  speed->x0 = distance->x0, speed->x1 = distance->x1;
  ScaleCharts(s.selection.empty() ? nullptr : &s.Shown()[s.selection.front()], s.document.rate_hz(),
              distance, speed);
}

std::optional<double> TimelineTimeAt(const ViewerState& s, const Eigen::Vector2d& px) {
  plot::Chart distance, speed;
  PlaceTimelineCharts(s, &distance, &speed);
  for (const plot::Chart* c : {&distance, &speed}) {
    const cv::Rect& a = c->area;
    if (px.x() >= a.x && px.x() < a.x + a.width && px.y() >= a.y && px.y() < a.y + a.height)
      return c->x0 + (px.x() - a.x) / a.width * (c->x1 - c->x0);
  }
  return std::nullopt;
}

std::optional<double> TimelineColumnTimeAt(const ViewerState& s, const Eigen::Vector2d& px) {
  plot::Chart distance, speed;
  PlaceTimelineCharts(s, &distance, &speed);
  const int strip_top = LayoutOf(s.options).timeline_top_px + kStripTop;
  for (const plot::Chart* c : {&distance, &speed}) {
    const cv::Rect& a = c->area;
    if (px.x() >= a.x && px.x() < a.x + a.width && px.y() >= strip_top && px.y() < a.y + a.height)
      return c->x0 + (px.x() - a.x) / a.width * (c->x1 - c->x0);
  }
  return std::nullopt;
}

bool InGapStrip(const ViewerState& s, const Eigen::Vector2d& px) {
  const int strip_top = LayoutOf(s.options).timeline_top_px + kStripTop;
  return px.y() >= strip_top && px.y() < strip_top + kStripPx &&
         TimelineColumnTimeAt(s, px).has_value();
}

std::vector<size_t> GapStripMarkersBetween(const ViewerState& s, double y0, double y1) {
  const int n = static_cast<int>(s.document.markers().size());
  const int strip_top = LayoutOf(s.options).timeline_top_px + kStripTop;
  const int lo =
      std::clamp(static_cast<int>(std::floor(std::min(y0, y1))) - strip_top, 0, kStripPx - 1);
  const int hi =
      std::clamp(static_cast<int>(std::floor(std::max(y0, y1))) - strip_top, 0, kStripPx - 1);
  // Strip row y shows the bands of markers [y n / rows, (y + 1) n / rows), at least one.
  std::vector<size_t> markers;
  const int k0 = lo * n / kStripPx, k1 = std::min(n, std::max(k0 + 1, (hi + 1) * n / kStripPx));
  for (int k = k0; k < k1; ++k) markers.push_back(static_cast<size_t>(k));
  return markers;
}

void DrawTimeline(const ViewerState& s, cv::Mat* frame, RenderedFrame* out) {
  PlaceTimelineCharts(s, &out->distance, &out->speed);
  const MarkerMotions* m = s.selection.empty() ? nullptr : &s.Shown()[s.selection.front()];
  if (const std::optional<TimeRange> r = ShownRange(s)) {
    for (const plot::Chart* c : {&out->distance, &out->speed}) {
      const cv::Point2d a = c->ToPixel(r->start_s, c->y1), b = c->ToPixel(r->end_s, c->y0);
      cv::rectangle(*frame, cv::Point(static_cast<int>(a.x), static_cast<int>(a.y)),
                    cv::Point(static_cast<int>(b.x), static_cast<int>(b.y)), kRangeShade,
                    cv::FILLED);
    }
  }
  const int strip_top = LayoutOf(s.options).timeline_top_px + kStripTop;
  for (const plot::Chart* c : {&out->distance, &out->speed}) DrawGapStrip(s, *c, strip_top, *frame);
  DrawSampleSpan(s, *out, strip_top, *frame);
  plot::DrawText(*frame, "gaps", {8, strip_top + 0.5 * kStripPx + 4}, 0.4, plot::kBlack, -1);
  const int marks_top = LayoutOf(s.options).timeline_top_px + kMarksTop;
  for (const plot::Chart* c : {&out->distance, &out->speed})
    DrawWarningMarks(s, *c, marks_top, *frame);
  if (!s.warnings.empty())
    plot::DrawText(*frame, "warnings", {8, marks_top + kMarksPx - 0.5}, 0.32, plot::kBlack, -1);
  const std::string name = m ? m->name + ": " : "select a marker: ";
  out->distance.DrawAxes(*frame, "time (s)", name + "S(t), distance along the path (mm)", "");
  out->speed.DrawAxes(*frame, "time (s)", name + "V(t) = S'(t), speed (mm/s)", "");
  if (m) DrawCurves(*m, MarkerColour(s.selection.front()), *out, *frame, s.document.rate_hz());
  // The playhead: one pixel column across each chart.
  for (const plot::Chart* c : {&out->distance, &out->speed}) {
    const int x = static_cast<int>(std::lround(c->ToPixel(s.time_s, c->y0).x));
    if (x < c->area.x || x >= c->area.x + c->area.width) continue;
    cv::line(*frame, {x, c->area.y}, {x, c->area.y + c->area.height - 1}, kPlayheadColour, 1,
             cv::LINE_8);
  }
}

}  // namespace mocap::view
