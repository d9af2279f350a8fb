#include "fit_markers.h"

#include <algorithm>

namespace mocap::tool {

Result<std::vector<FittedMarker>> FitEveryMarker(const Take& take, const FitOptions& options,
                                                 const std::string& file,
                                                 const std::vector<std::string>& only) {
  std::vector<FittedMarker> fits;
  for (size_t k = 0; k < take.tracks.size(); ++k) {
    const Track& track = take.tracks[k];
    if (!track.IsMarker()) continue;
    if (!only.empty() && std::find(only.begin(), only.end(), track.name) == only.end()) continue;
    Result<TrackFit> fit = FitTrack(track, take.frame_rate_hz, take.first_frame, options);
    if (!fit.ok()) {
      return Status(fit.status().code(),
                    file + ": marker '" + track.name + "': " + fit.status().ToString());
    }
    fits.push_back({k, std::move(fit).value()});
  }
  return fits;
}

}  // namespace mocap::tool
