#include "state_json.h"

#include <cmath>

#include "drags.h"
#include "edit_json.h"
#include "range_bars.h"

namespace mocap::view {
namespace {

using Json = nlohmann::ordered_json;

Json Vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json CameraJson(const ViewerState& s, const Camera& c) {
  return {{"view", plot::ViewKindName(s.view_kind)},
          {"up", s.camera.up == UpAxis::kZ ? "z" : "y"},
          {"eye_mm", Vec(c.eye)},
          {"target_mm", Vec(c.target)},
          {"up_vector", Vec(c.up)},
          {"azimuth_deg", s.camera.azimuth_deg},
          {"elevation_deg", s.camera.elevation_deg},
          {"distance_mm", s.camera.distance_mm},
          {"vertical_fov_deg", c.vertical_fov_deg},
          {"width_px", c.width_px},
          {"height_px", c.height_px}};
}

// Where the camera shows a point: [x, y] in the frame's pixels, or null behind it.
Json ScreenPx(const Camera& c, const Eigen::Vector3d& p) {
  if (!p.allFinite() || (p - c.eye).dot(c.Forward()) <= 0.0) return nullptr;
  const Eigen::Vector2d px = c.Project(p);
  return Json::array({px.x(), px.y()});
}

Json MarkersJson(const ViewerState& s, const Camera& c) {
  Json markers = Json::array();
  for (size_t k = 0; k < s.Shown().size(); ++k) {
    const Eigen::Vector3d p = s.PositionAt(k);
    Json m = {{"name", s.Shown()[k].name}, {"position_mm", nullptr}, {"screen_px", nullptr}};
    if (p.allFinite()) {
      m["position_mm"] = Vec(p);
      m["screen_px"] = ScreenPx(c, p);
    }
    // A selected marker's next tick (what a velocity drag grabs), within its piece.
    const Motion* piece = PieceAt(s.Shown()[k], s.time_s);
    const double tick = s.NextTickTime(k);
    if (s.IsSelected(k) && piece != nullptr && tick <= piece->EndTime())
      m["next_tick"] = {{"time_s", tick}, {"screen_px", ScreenPx(c, piece->Position(tick))}};
    markers.push_back(std::move(m));
  }
  return markers;
}

// The edit range on show and where its bars cross the first selected marker's path.
Json RangeJson(const ViewerState& s, const Camera& c) {
  const std::optional<TimeRange> r = ShownRange(s);
  if (!r) return nullptr;
  const Motion* piece = PieceAt(s.Shown()[s.selection.front()], s.time_s);
  Json bars = Json::array();
  for (double t : {r->start_s, r->end_s}) {
    RangeBar bar;
    if (!RangeBarAt(*piece, t, c, &bar)) {
      bars.push_back(nullptr);
      continue;
    }
    bars.push_back({{"ends_px", Json::array({Json::array({bar.a.x(), bar.a.y()}),
                                             Json::array({bar.b.x(), bar.b.y()})})},
                    {"orientation", BarOrientationName(bar.orientation)}});
  }
  return {{"start_s", r->start_s},
          {"end_s", r->end_s},
          {"start_px", ScreenPx(c, piece->Position(r->start_s))},
          {"end_px", ScreenPx(c, piece->Position(r->end_s))},
          {"bars", bars}};
}

Json ChartJson(const plot::Chart& c) {
  return {{"x_px", c.area.x},           {"y_px", c.area.y}, {"width_px", c.area.width},
          {"height_px", c.area.height}, {"t0_s", c.x0},     {"t1_s", c.x1}};
}

// The fit's warnings, each with its marks' columns over the S and V charts.
Json WarningsJson(const ViewerState& s, const RenderedFrame& f) {
  Json warnings = Json::array();
  for (const Warning& w : s.warnings) {
    warnings.push_back({{"frame", w.frame + s.document.take().frame_number_base},
                        {"marker", s.Shown()[w.marker].name},
                        {"kind", WarningKindName(w.kind)},
                        {"frames", w.rows},
                        {"columns_px", Json::array({WarningColumnPx(s, f.distance, w),
                                                    WarningColumnPx(s, f.speed, w)})}});
  }
  return warnings;
}

}  // namespace

Json StateJson(const ViewerState& s, const RenderedFrame& f) {
  Json selection = Json::array();
  for (size_t k : s.selection) selection.push_back(s.Shown()[k].name);
  const Json edits = Json::parse(tool::EditListText(s.document.AppliedEdits()))["edits"];
  Json playhead = Json::array();
  for (const plot::Chart* c : {&f.distance, &f.speed})
    playhead.push_back(std::lround(c->ToPixel(s.time_s, c->y0).x));
  return {{"time_s", s.time_s},
          {"frame", s.FileFrame()},
          {"camera", CameraJson(s, f.camera)},
          {"selection", selection},
          {"tool", ToolName(s.tool)},
          {"keep", s.keep == Keep::kDuration ? "duration" : "velocity"},
          {"continuity", s.continuity == Continuity::kC1 ? "C1" : "C2"},
          {"range_half_width_s", s.options.range_half_width_s},
          {"edits", edits},
          {"edits_applied", s.document.applied_count()},
          {"edits_total", s.document.edit_count()},
          {"last_refusal", s.last_refusal},
          {"markers", MarkersJson(s, f.camera)},
          {"range", RangeJson(s, f.camera)},
          {"warnings", WarningsJson(s, f)},
          {"timeline",
           {{"playhead_columns_px", playhead},
            {"charts_px", Json::array({ChartJson(f.distance), ChartJson(f.speed)})},
            {"warning_marks_row_px", WarningMarksRowPx(s)}}}};
}

}  // namespace mocap::view
