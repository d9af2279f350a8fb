#include "point_kinds.h"

#include <fmt/core.h>

namespace mocap::tool {
namespace {

constexpr PointKind kOtherKinds[] = {PointKind::kAngle, PointKind::kForce,  PointKind::kMoment,
                                     PointKind::kPower, PointKind::kScalar, PointKind::kReaction,
                                     PointKind::kOther};

const char* Article(PointKind kind) {
  return kind == PointKind::kAngle || kind == PointKind::kOther ? "an" : "a";
}

}  // namespace

const Track* NonMarkerNamed(const Take& take, const std::string& name) {
  const Track* other = nullptr;
  for (const Track& t : take.tracks) {
    if (t.name != name) continue;
    if (t.IsMarker()) return nullptr;
    if (other == nullptr) other = &t;
  }
  return other;
}

std::string NotAMarker(const Track& track, const std::string& what) {
  return fmt::format("'{}' is {} {}, not a marker; {}", track.name, Article(track.kind),
                     PointKindName(track.kind), what);
}

nlohmann::ordered_json NonMarkerPointsJson(const Take& take) {
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (const Track& t : take.tracks) {
    if (!t.IsMarker()) points.push_back({{"name", t.name}, {"kind", PointKindName(t.kind)}});
  }
  return points;
}

nlohmann::ordered_json NonMarkerCountsJson(const Take& take) {
  nlohmann::ordered_json counts = nlohmann::ordered_json::object();
  for (PointKind kind : kOtherKinds) {
    int64_t n = 0;
    for (const Track& t : take.tracks) n += t.kind == kind ? 1 : 0;
    if (n > 0) counts[PointKindName(kind)] = n;
  }
  return counts;
}

std::string NonMarkerCountsText(const Take& take) {
  std::string text;
  for (PointKind kind : kOtherKinds) {
    int64_t n = 0;
    for (const Track& t : take.tracks) n += t.kind == kind ? 1 : 0;
    if (n == 0) continue;
    text += fmt::format("{}{} {}{}", text.empty() ? "" : ", ", n, PointKindName(kind),
                        n == 1 ? "" : "s");
  }
  return text;
}

int64_t MarkerCount(const Take& take) {
  int64_t n = 0;
  for (const Track& t : take.tracks) n += t.IsMarker() ? 1 : 0;
  return n;
}

Take MarkersOnly(const Take& take, std::vector<size_t>* index) {
  Take out;
  out.frame_rate_hz = take.frame_rate_hz;
  out.first_frame = take.first_frame;
  out.frame_number_base = take.frame_number_base;
  out.source_format = take.source_format;
  out.properties = take.properties;
  out.c3d = take.c3d;
  out.bvh = take.bvh;
  std::vector<size_t> kept;
  for (size_t k = 0; k < take.tracks.size(); ++k) {
    if (!take.tracks[k].IsMarker()) continue;
    kept.push_back(k);
    out.tracks.push_back(take.tracks[k]);
  }
  if (out.c3d && out.c3d->camera_masks.cols() == static_cast<Eigen::Index>(take.tracks.size())) {
    Eigen::Matrix<uint8_t, Eigen::Dynamic, Eigen::Dynamic> masks(
        out.c3d->camera_masks.rows(), static_cast<Eigen::Index>(kept.size()));
    for (size_t j = 0; j < kept.size(); ++j)
      masks.col(static_cast<Eigen::Index>(j)) =
          take.c3d->camera_masks.col(static_cast<Eigen::Index>(kept[j]));
    out.c3d->camera_masks = std::move(masks);
  }
  if (index != nullptr) *index = std::move(kept);
  return out;
}

}  // namespace mocap::tool
