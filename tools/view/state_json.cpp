#include "state_json.h"

#include <cmath>

#include "edit_json.h"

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

Json MarkersJson(const ViewerState& s, const Camera& c) {
  Json markers = Json::array();
  for (size_t k = 0; k < s.Shown().size(); ++k) {
    const Eigen::Vector3d p = s.PositionAt(k);
    Json m = {{"name", s.Shown()[k].name}, {"position_mm", nullptr}, {"screen_px", nullptr}};
    if (p.allFinite()) {
      m["position_mm"] = Vec(p);
      if ((p - c.eye).dot(c.Forward()) > 0.0) {
        const Eigen::Vector2d px = c.Project(p);
        m["screen_px"] = Json::array({px.x(), px.y()});
      }
    }
    markers.push_back(std::move(m));
  }
  return markers;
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
          {"frame", s.Frame()},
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
          {"timeline", {{"playhead_columns_px", playhead}}}};
}

}  // namespace mocap::view
