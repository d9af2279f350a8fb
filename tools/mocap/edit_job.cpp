#include "edit_job.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "edit_json.h"
#include "mocap/motion/resample.h"
#include "mocap/take/limits.h"

namespace mocap::tool {
namespace {

// The points that are not markers as read, cut or padded with gaps to `count` frames.
void FitNonMarkerTrack(int64_t count, Track* track) {
  const int64_t had = track->FrameCount();
  if (count == had) return;
  Eigen::MatrixX3d values = Eigen::MatrixX3d::Constant(count, 3, std::nan(""));
  const int64_t keep = std::min(had, count);
  values.topRows(keep) = track->positions_mm.topRows(keep);
  track->positions_mm = std::move(values);
  if (track->residuals.size() == had) {
    Eigen::VectorXd residuals = Eigen::VectorXd::Constant(count, -1.0);
    residuals.head(keep) = track->residuals.head(keep);
    track->residuals = std::move(residuals);
  }
}

// The markers' edited motions in their tracks (markers[j] is the j-th marker track); the
// other points as read, cut or padded with gaps when the edits changed the duration.
void PlaceTracks(const Take& take, const std::vector<MarkerMotions>& markers, int64_t count,
                 Take* out) {
  const FrameTimes frames{take.StartTime(), take.frame_rate_hz, count};
  size_t next_marker = 0;
  for (Track& track : out->tracks) {
    if (!track.IsMarker()) {
      FitNonMarkerTrack(count, &track);
      continue;
    }
    std::vector<const Motion*> pieces;
    for (const Motion& p : markers[next_marker++].pieces) pieces.push_back(&p);
    track.positions_mm = ResamplePieces(pieces, frames);
    track.residuals = Eigen::VectorXd::Zero(count);
    for (int64_t i = 0; i < count; ++i) {
      if (!track.positions_mm.row(i).allFinite()) track.residuals[i] = -1.0;
    }
  }
}

// A C3D take's camera masks at the new frame count (the points that are not markers keep
// theirs), and its analog channels left out when the duration changed.
void FitC3dRecord(const Take& take, int64_t count, Take* out, std::vector<std::string>* warnings) {
  const auto& masks = take.c3d->camera_masks;
  const bool have = masks.rows() == take.FrameCount() &&
                    masks.cols() == static_cast<Eigen::Index>(take.tracks.size());
  out->c3d->camera_masks.setZero(count, static_cast<Eigen::Index>(out->tracks.size()));
  const int64_t keep = std::min(count, take.FrameCount());
  for (size_t k = 0; k < take.tracks.size() && have; ++k) {
    const Eigen::Index c = static_cast<Eigen::Index>(k);
    if (!take.tracks[k].IsMarker())
      out->c3d->camera_masks.col(c).head(keep) = masks.col(c).head(keep);
  }
  if (count != take.FrameCount() && out->c3d->analog.size() > 0) {
    warnings->push_back(fmt::format(
        "the edits changed the duration ({} -> {} frames); the analog channels are left out",
        take.FrameCount(), count));
    out->c3d->analog.resize(0, 0);
    out->c3d->analog_samples_per_frame = 0;
  }
}

}  // namespace

Result<std::vector<MarkerMotions>> FitTakeForEdits(const Take& take, const FitOptions& options,
                                                   const std::string& file,
                                                   std::vector<std::string>* warnings,
                                                   bool capture_kept) {
  Result<std::vector<MarkerMotions>> fitted = FitMarkerMotions(take, options, file);
  if (!fitted.ok()) return fitted.status();
  const std::vector<MarkerMotions>& markers = *fitted;
  // A marker whose samples make no motion (no two of them close enough to bridge) has
  // nothing an edit could move or retime.
  // markers[k] is the k-th marker track (the points that are not markers are not fitted).
  std::vector<size_t> marker_tracks;
  for (size_t t = 0; t < take.tracks.size(); ++t) {
    if (take.tracks[t].IsMarker()) marker_tracks.push_back(t);
  }
  for (size_t k = 0; k < markers.size(); ++k) {
    const int64_t valid = take.tracks[marker_tracks[k]].ValidCount();
    if (markers[k].pieces.empty() && valid > 0) {
      warnings->push_back(fmt::format(
          "marker '{}' has no fitted motion ({} valid sample{}, but no two kept ones within "
          "--max-gap-s {} s of each other): {}",
          markers[k].name, valid, valid == 1 ? "" : "s", options.max_gap_s,
          capture_kept ? "no edit can move it; it is written as captured where no edit acts, "
                         "as gaps elsewhere"
                       : "it is written as gaps, whatever the edits"));
    }
  }
  return fitted;
}

Result<int64_t> EditedFrameCount(const Take& take, const std::vector<MarkerMotions>& markers,
                                 double duration_change_s) {
  double end = take.EndTime() + duration_change_s;
  for (const MarkerMotions& m : markers) {
    for (const Motion& p : m.pieces) end = std::max(end, p.EndTime());
  }
  const double frames_needed = std::floor((end - take.StartTime()) * take.frame_rate_hz + 1e-6) + 1;
  if (Status s = CheckTakeSize(frames_needed, static_cast<double>(take.tracks.size()),
                               "after the edits the take");
      !s.ok()) {
    return s;
  }
  return static_cast<int64_t>(frames_needed);
}

Take EditedTake(const Take& take, const std::vector<MarkerMotions>& markers, int64_t count,
                std::vector<std::string>* warnings) {
  Take out = take;
  PlaceTracks(take, markers, count, &out);
  if (out.c3d) FitC3dRecord(take, count, &out, warnings);
  return out;
}

}  // namespace mocap::tool
