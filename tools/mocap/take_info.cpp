#include "take_info.h"

#include "mocap/take/labels.h"
#include "point_kinds.h"

namespace mocap::tool {

std::string SourceUnits(const Take& take) {
  if (take.c3d) return take.c3d->units;
  const std::string units = take.Property("units");
  return units.empty() ? "mm" : units;
}

TakeInfo DescribeTake(const Take& take) {
  TakeInfo info;
  info.frames = take.FrameCount();
  info.first = take.first_frame + take.frame_number_base;
  info.analog_channels = take.c3d ? static_cast<int>(take.c3d->analog.cols()) : 0;
  info.analog_rate = take.c3d ? take.frame_rate_hz * take.c3d->analog_samples_per_frame : 0.0;
  for (const Track& t : take.tracks) {
    const GapSummary g = SummarizeGaps(t);
    nlohmann::ordered_json entry = {{"name", t.name}};
    if (!t.IsMarker()) entry["kind"] = PointKindName(t.kind);
    entry["valid_frames"] = info.frames - g.missing_frames;
    entry["gaps"] = g.gaps;
    entry["missing_frames"] = g.missing_frames;
    entry["longest_gap_frames"] = g.longest_gap_frames;
    entry["quantum_mm"] = t.quantum_mm;
    if (t.IsMarker())
      entry["capture_sigma_mm"] = t.capture_sigma_mm;  // 0: a capture (see docs/reports.md)
    (t.IsMarker() ? info.markers : info.others).push_back(std::move(entry));
  }
  return info;
}

// The labels that several points share (take/labels.h): each with its points' indices and
// the names that address them.
nlohmann::ordered_json DuplicateLabelsJson(const Take& take) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const RepeatedLabel& r : RepeatedLabels(take)) {
    out.push_back({{"label", r.label},
                   {"count", r.points.size()},
                   {"point_indices", r.points},
                   {"names", r.names}});
  }
  return out;
}

// `mocap info --json` (schema in docs/reports.md).
nlohmann::ordered_json InfoJson(const std::string& path, const TakeRead& read,
                                const TakeInfo& info) {
  const Take& take = read.take;
  nlohmann::ordered_json j;
  j["file"] = path;
  j["format"] = take.source_format;
  j["frame_rate_hz"] = take.frame_rate_hz;
  j["first_frame"] = info.first;
  j["last_frame"] = info.first + info.frames - 1;
  j["frame_count"] = info.frames;
  j["duration_s"] = static_cast<double>(info.frames) / take.frame_rate_hz;
  j["units"] = SourceUnits(take);
  j["marker_count"] = MarkerCount(take);
  j["non_marker_count"] = static_cast<int64_t>(take.tracks.size()) - MarkerCount(take);
  j["non_marker_kinds"] = NonMarkerCountsJson(take);
  j["analog_channels"] = info.analog_channels;
  j["analog_rate_hz"] = info.analog_rate;
  j["markers"] = info.markers;
  j["non_marker_points"] = info.others;
  j["duplicate_labels"] = DuplicateLabelsJson(take);
  j["warnings"] = read.warnings;
  return j;
}

}  // namespace mocap::tool
