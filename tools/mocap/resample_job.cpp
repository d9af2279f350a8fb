#include "resample_job.h"

#include <cmath>
#include <utility>

#include "mocap/take/resample_linear.h"
#include "point_kinds.h"

namespace mocap::tool {
namespace {

// The output: the markers interpolated, the other points in their places among them.
void CarryOtherPoints(const Take& in, const InterpolateTakeResult& result, Resampled* r) {
  Take& out = r->take;
  // The grid InterpolateTake lays (set here too, for a take without any marker).
  const FrameTimes grid = in.FrameCount() > 0
                              ? FrameTimesWithin(in.StartTime(), in.EndTime(), out.frame_rate_hz)
                              : FrameTimes{0.0, out.frame_rate_hz, 0};
  out.first_frame = static_cast<int64_t>(std::llround(grid.first_time_s * out.frame_rate_hz));
  std::vector<Track> tracks;
  size_t next = 0;
  for (const Track& t : in.tracks) {
    if (t.IsMarker()) {
      if (next < out.tracks.size() && out.tracks[next].name == t.name) {
        tracks.push_back(std::move(out.tracks[next]));
        r->runs.push_back(result.runs[next]);
        r->segments.push_back(result.segments[next]);
        ++next;
      }
      continue;
    }
    tracks.push_back(ResampleLinear(t, in, grid));
    r->runs.push_back(-1);
    r->segments.push_back(-1);
  }
  out.tracks = std::move(tracks);
}

}  // namespace

Result<Resampled> ResampleTakeMarkers(const Take& in, const InterpolateTakeOptions& options) {
  const bool all_markers = MarkerCount(in) == static_cast<int64_t>(in.tracks.size());
  Result<InterpolateTakeResult> result =
      InterpolateTake(all_markers ? in : MarkersOnly(in), options);
  if (!result.ok()) return result.status();
  Resampled r;
  r.take = std::move(result->take);
  if (!all_markers) {
    CarryOtherPoints(in, *result, &r);
  } else {
    r.runs = result->runs;
    r.segments = result->segments;
  }
  return r;
}

}  // namespace mocap::tool
