#include "fit_json.h"

#include <vector>

#include "point_kinds.h"

namespace mocap::tool {
namespace {

nlohmann::ordered_json PathJson(const PiecewiseBezier3& q) {
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (const Bezier3& s : q.segments()) {
    nlohmann::ordered_json seg = nlohmann::ordered_json::array();
    for (const Eigen::Vector3d& b : s.b) seg.push_back({b.x(), b.y(), b.z()});
    points.push_back(seg);
  }
  return {{"knots", q.knots()}, {"control_points_mm", points}};
}

nlohmann::ordered_json GraphJson(const PiecewiseBezier1& s) {
  nlohmann::ordered_json values = nlohmann::ordered_json::array();
  for (const Bezier1& seg : s.segments())
    values.push_back({seg.b[0], seg.b[1], seg.b[2], seg.b[3]});
  return {{"knots_s", s.knots()}, {"control_points_mm", values}};
}

}  // namespace

nlohmann::ordered_json MarkerFitJson(const Track& track, const TrackFit& fit, int64_t base) {
  nlohmann::ordered_json pieces = nlohmann::ordered_json::array();
  for (const FitPiece& piece : fit.pieces) {
    pieces.push_back({{"first_frame", base + piece.rows.first},
                      {"last_frame", base + piece.rows.last},
                      {"path", PathJson(piece.motion.path().curve())},
                      {"graph", GraphJson(piece.motion.graph().curve())}});
  }
  std::vector<int64_t> outliers;
  for (int64_t r : fit.outliers) outliers.push_back(base + r);
  return {{"name", track.name},
          {"noise_sigma_mm", fit.noise.sigma_mm},
          {"tolerance_mm", fit.tolerance_mm},
          {"max_error_mm", fit.max_error_mm},
          {"rms_error_mm", fit.rms_error_mm},
          {"segments", fit.segments},
          {"graph_keys", fit.graph_keys},
          {"graph_max_error_mm", fit.graph_max_error_mm},
          {"refinement",
           {{"cost_before_mm2", fit.refine.cost_before},
            {"cost_after_mm2", fit.refine.cost_after},
            {"solver_iterations", fit.refine.solver_iterations},
            {"reverted_segments", fit.refine.reverted_segments},
            {"loop_reverted_segments", fit.refine.loop_reverted_segments}}},
          {"space_time",
           {{"max_error_mm", fit.max_space_time_error_mm},
            {"misses", fit.space_time_misses},
            {"pinned_samples", fit.pinned_samples},
            {"max_arc_ratio", fit.max_arc_ratio},
            {"repaired_segments", fit.repaired_segments},
            {"graph_speed_keys", fit.graph_speed_keys},
            {"low_tolerance", fit.low_tolerance}}},
          {"outlier_frames", outliers},
          {"pieces", pieces}};
}

nlohmann::ordered_json FitJson(const std::string& input, const Take& take,
                               const nlohmann::ordered_json& markers) {
  return {{"file", input},
          {"frame_rate_hz", take.frame_rate_hz},
          {"first_frame", take.first_frame + take.frame_number_base},
          {"frame_count", take.FrameCount()},
          {"markers", markers},
          {"non_marker_points", NonMarkerPointsJson(take)}};
}

}  // namespace mocap::tool
