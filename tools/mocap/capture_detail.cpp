#include "capture_detail.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "mocap/motion/resample.h"

namespace mocap::tool {
namespace {

bool Names(const Edit& e, const std::string& marker) {
  return e.markers.empty() ||
         std::find(e.markers.begin(), e.markers.end(), marker) != e.markers.end();
}

// Where an output time of one marker comes from: the input time, and whether an edit acts
// there (and whether a remove_samples took the frame out).
struct Source {
  double time_s = 0.0;
  bool touched = false;
  bool removed = false;
};

// The edits that act on a marker (`acts[i]`: edit i names it) undone from the last back: each
// edit's range is on the clock of the edits before it, which is where the walk stands when it
// reaches it.
Source SourceOf(double t, const std::vector<char>& acts, const Take& take,
                const std::vector<Edit>& edits, const BvhEditTrail& trail) {
  Source s{t, false, false};
  const int64_t number0 = take.frame_number_base + take.first_frame;
  for (size_t i = std::min(edits.size(), trail.applied.size()); i-- > 0;) {
    const Edit& e = edits[i];
    const AppliedEdit& a = trail.applied[i];
    if (!acts[i] || e.op == EditOp::kRotate) continue;
    if (a.timing) {
      const TimeWarp& w = trail.clock.warp(a.warps_before);
      if (s.time_s > w.range().start_s && s.time_s < w.range().end_s) s.touched = true;
      s.time_s = w(s.time_s);
    } else if (e.op == EditOp::kRemoveSamples) {
      const double row = (s.time_s - take.StartTime()) * take.frame_rate_hz;
      const double number = std::round(row) + static_cast<double>(number0);
      if (std::abs(row - std::round(row)) < 1e-6 && number >= static_cast<double>(e.frame_first) &&
          number <= static_cast<double>(e.frame_last)) {
        s.touched = s.removed = true;
      }
    } else {
      // A spatial edit; one that changes the duration (keep velocity, time/arc-length scale)
      // moves the later frames by as much, its range stretched over the new width.
      const double change = a.duration_change_s;
      const double start = e.range.start_s, end = e.range.end_s + change;
      if (s.time_s > start && s.time_s < end) {
        s.touched = true;
        if (change != 0.0)
          s.time_s = start + (s.time_s - start) * (e.range.Width() / (end - start));
      } else if (s.time_s >= end) {
        s.time_s -= change;
      }
    }
  }
  return s;
}

// One marker's capture and its residual from the unedited fit at the input's frames.
struct CaptureRows {
  const Track* track;
  Eigen::MatrixX3d residual;  // capture - P; NaN where either is missing

  // The residual at fractional frame `f`, linear between its two frames (one of them alone
  // where the other has none; zero where neither has one).
  Eigen::RowVector3d At(double f) const {
    const Eigen::Index n = residual.rows();
    const Eigen::Index f0 =
        std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::floor(f)), 0, n - 1);
    const Eigen::Index f1 = std::min<Eigen::Index>(f0 + 1, n - 1);
    const double a = std::clamp(f - static_cast<double>(f0), 0.0, 1.0);
    const bool h0 = residual.row(f0).allFinite(), h1 = residual.row(f1).allFinite();
    if (h0 && h1) return (1.0 - a) * residual.row(f0) + a * residual.row(f1);
    if (h0) return residual.row(f0);
    if (h1) return residual.row(f1);
    return Eigen::RowVector3d::Zero();
  }
};

// Where every output frame of the markers that the same edits act on comes from: found once
// for all of them (a timing edit of every marker is one walk a frame, not one a marker).
std::vector<Source> SourcesOf(const std::vector<char>& acts, int64_t count, const Take& take,
                              const std::vector<Edit>& edits, const BvhEditTrail& trail) {
  std::vector<Source> sources(static_cast<size_t>(std::max<int64_t>(count, 0)));
  for (int64_t i = 0; i < count; ++i) {
    sources[static_cast<size_t>(i)] = SourceOf(
        take.StartTime() + static_cast<double>(i) / take.frame_rate_hz, acts, take, edits, trail);
  }
  return sources;
}

void CarryMarker(const Take& take, const std::vector<Source>& sources, const CaptureRows& capture,
                 size_t track_index, Take* out) {
  Track& o = out->tracks[track_index];
  const Track& in = *capture.track;
  const int64_t n = take.FrameCount();
  const bool masks = out->c3d && take.c3d && take.c3d->camera_masks.rows() == n &&
                     out->c3d->camera_masks.rows() == o.FrameCount();
  for (int64_t i = 0; i < o.FrameCount() && i < static_cast<int64_t>(sources.size()); ++i) {
    const Source& s = sources[static_cast<size_t>(i)];
    const double f = (s.time_s - take.StartTime()) * take.frame_rate_hz;
    const double frame = std::round(f);
    if (!s.touched && std::abs(f - frame) < 1e-6 && frame >= 0 && frame < static_cast<double>(n)) {
      const Eigen::Index k = static_cast<Eigen::Index>(frame);
      o.positions_mm.row(i) = in.positions_mm.row(k);  // the captured sample itself
      o.residuals[i] = in.residuals.size() == n ? in.residuals[k] : 0.0;
      if (!in.IsValid(k)) o.residuals[i] = -1.0;
      if (masks) {
        const Eigen::Index c = static_cast<Eigen::Index>(track_index);
        out->c3d->camera_masks(i, c) = take.c3d->camera_masks(k, c);
      }
      continue;
    }
    if (s.removed || !o.positions_mm.row(i).allFinite() || n == 0) continue;
    o.positions_mm.row(i) += capture.At(std::clamp(f, 0.0, static_cast<double>(n - 1)));
  }
}

}  // namespace

void CarryCaptureDetail(const Take& take, const std::vector<Edit>& edits, const BvhEditTrail& trail,
                        const std::vector<MarkerMotions>& fitted, Take* out) {
  const FrameTimes frames{take.StartTime(), take.frame_rate_hz, take.FrameCount()};
  std::map<std::vector<char>, std::vector<Source>> by_edits;  // the sources, per set of edits
  size_t j = 0;                                               // fitted[j]: the j-th marker track
  for (size_t k = 0; k < take.tracks.size() && k < out->tracks.size(); ++k) {
    if (!take.tracks[k].IsMarker()) continue;
    if (j >= fitted.size()) break;
    std::vector<const Motion*> pieces;
    for (const Motion& p : fitted[j++].pieces) pieces.push_back(&p);
    const CaptureRows capture{&take.tracks[k],
                              take.tracks[k].positions_mm - ResamplePieces(pieces, frames)};
    std::vector<char> acts(edits.size());
    for (size_t e = 0; e < edits.size(); ++e) acts[e] = Names(edits[e], take.tracks[k].name);
    auto found = by_edits.find(acts);
    if (found == by_edits.end()) {
      found =
          by_edits.emplace(acts, SourcesOf(acts, out->tracks[k].FrameCount(), take, edits, trail))
              .first;
    }
    CarryMarker(take, found->second, capture, k, out);
  }
}

}  // namespace mocap::tool
