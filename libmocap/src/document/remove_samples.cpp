#include "mocap/document/remove_samples.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "mocap/fit/fit.h"
#include "mocap/motion/resample.h"

namespace mocap {

Status RemoveSamplesOptions::Validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(refit_tolerance_mm))
    return Status(ErrorCode::kInvalidArgument, "refit_tolerance_mm must be finite and > 0");
  if (!positive(fill_noise_sigma_mm))
    return Status(ErrorCode::kInvalidArgument, "fill_noise_sigma_mm must be finite and > 0");
  if (!positive(fill_tolerance_mm))
    return Status(ErrorCode::kInvalidArgument, "fill_tolerance_mm must be finite and > 0");
  return fill.Validate();
}

namespace {

// The fit of a piece's frames: close to the motion they were sampled from, which carries
// no noise to estimate, smooth away or leave out as spikes.
FitOptions RefitOptions(const RemoveSamplesOptions& o) {
  FitOptions f;
  f.tolerance_mm = o.refit_tolerance_mm;
  f.noise_sigma_mm = o.refit_tolerance_mm / 10.0;
  f.noise_floor_mm = 0.0;
  f.remove_outliers = false;
  f.graph_smoothing_s = 0.0;
  f.lean_fraction = 0.0;
  f.residual_weights = false;
  f.segment_noise_test = false;
  f.position_guarantee = true;
  f.max_gap_s = o.fill.max_gap_s;
  return f;
}

// "[first, last]".
std::string Span(int64_t first, int64_t last) {
  return "[" + std::to_string(first) + ", " + std::to_string(last) + "]";
}

// The rows the take's grid needs for the motions: the take's own, or up to the latest end.
int64_t GridRows(const Take& take, const std::vector<MarkerMotions>& markers) {
  double end = take.EndTime();
  for (const MarkerMotions& m : markers) {
    for (const Motion& p : m.pieces) end = std::max(end, p.EndTime());
  }
  const double rows = std::floor((end - take.StartTime()) * take.frame_rate_hz + 1e-6) + 1;
  return std::max<int64_t>(take.FrameCount(), static_cast<int64_t>(rows));
}

// One piece sampled at the grid: its positions (NaN off the piece) and its first and last
// covered rows (an empty range when it covers none).
struct PieceRows {
  Eigen::MatrixX3d positions;
  FrameRange rows;
};

PieceRows SamplePiece(const Motion& piece, const FrameTimes& frames) {
  PieceRows out{ResamplePieces({&piece}, frames), FrameRange{0, -1}};
  int64_t first = -1, last = -1;
  for (int64_t i = 0; i < frames.count; ++i) {
    if (!out.positions.row(i).allFinite()) continue;
    if (first < 0) first = i;
    last = i;
  }
  if (first >= 0) out.rows = FrameRange{first, last};
  return out;
}

// The named markers, in the order named (all of them for none).
Result<std::vector<size_t>> NamedMarkers(const Edit& edit,
                                         const std::vector<MarkerMotions>& markers) {
  std::vector<size_t> named;
  if (edit.markers.empty()) {
    for (size_t j = 0; j < markers.size(); ++j) named.push_back(j);
  }
  for (const std::string& name : edit.markers) {
    const auto it = std::find_if(markers.begin(), markers.end(),
                                 [&](const MarkerMotions& m) { return m.name == name; });
    if (it == markers.end())
      return Status(ErrorCode::kInvalidArgument, "remove_samples: no marker named '" + name + "'");
    const size_t j = static_cast<size_t>(it - markers.begin());
    if (std::find(named.begin(), named.end(), j) == named.end()) named.push_back(j);
  }
  return named;
}

// Every marker at the grid, each piece on its own (`sampled`), and the take the fills read
// (`current`): the current motions, the removed frames taken out of every named marker (so
// that no named marker carries another's fill); `had`: how many positions each lost.
struct RemovalScene {
  FrameTimes frames;
  FrameRange removed;
  int64_t number0 = 0;  // row 0's number in the file
  std::vector<std::vector<PieceRows>> sampled;
  Take current;
  std::vector<int64_t> had;
};

RemovalScene SampleScene(const Take& take, const std::vector<MarkerMotions>& markers,
                         const std::vector<size_t>& named, int64_t count, FrameRange removed,
                         int64_t number0) {
  RemovalScene scene{FrameTimes{take.StartTime(), take.frame_rate_hz, count},
                     removed,
                     number0,
                     std::vector<std::vector<PieceRows>>(markers.size()),
                     {},
                     std::vector<int64_t>(markers.size(), 0)};
  Take& current = scene.current;
  current.frame_rate_hz = take.frame_rate_hz;
  current.first_frame = take.first_frame;
  current.frame_number_base = take.frame_number_base;
  current.tracks.resize(markers.size());
  for (size_t j = 0; j < markers.size(); ++j) {
    Track& track = current.tracks[j];
    track.name = markers[j].name;
    track.positions_mm = Eigen::MatrixX3d::Constant(count, 3, std::nan(""));
    for (const Motion& piece : markers[j].pieces) {
      scene.sampled[j].push_back(SamplePiece(piece, scene.frames));
      const PieceRows& p = scene.sampled[j].back();
      for (int64_t i = p.rows.first; i <= p.rows.last; ++i) {
        if (p.positions.row(i).allFinite()) track.positions_mm.row(i) = p.positions.row(i);
      }
    }
  }
  for (size_t j : named) {
    Track& track = current.tracks[j];
    for (int64_t i = removed.first; i <= removed.last; ++i) {
      if (track.IsValid(i)) ++scene.had[j];
      track.positions_mm.row(i).setConstant(std::nan(""));
    }
  }
  return scene;
}

// Piece `p` of marker `j`, which the removal cuts into: its frames without the removed
// ones (an inside stretch filled as the cleanup fills it), refitted; the motions in
// `pieces`, how the stretch was filled in `done`, frames left on their own in `warnings`.
Status RefitPiece(const RemovalScene& scene, const RemoveSamplesOptions& options, size_t j,
                  const PieceRows& rows, int64_t lo, int64_t hi, RemovedSamples* done,
                  std::vector<Motion>* pieces, std::vector<std::string>* warnings) {
  const std::string& name = scene.current.tracks[j].name;
  const int64_t count = scene.frames.count;
  Track samples;
  samples.name = name;
  samples.positions_mm = Eigen::MatrixX3d::Constant(count, 3, std::nan(""));
  samples.positions_mm.middleRows(rows.rows.first, rows.rows.size()) =
      rows.positions.middleRows(rows.rows.first, rows.rows.size());
  samples.positions_mm.middleRows(lo, hi - lo + 1).setConstant(std::nan(""));
  const bool inside = lo > rows.rows.first && hi < rows.rows.last;
  done->filled_by = "trimmed";
  if (inside) {
    Result<std::vector<GapFill>> fills = FillGaps(scene.current, j, options.fill_noise_sigma_mm,
                                                  options.fill_tolerance_mm, options.fill);
    if (!fills.ok()) return fills.status();
    done->filled_by = "";
    for (const GapFill& g : *fills) {
      if (g.rows.first != lo || g.rows.last != hi || g.refused) continue;
      samples.positions_mm.middleRows(lo, hi - lo + 1) = g.positions_mm;
      done->filled_by = FillMethodName(g.method);
    }
  }
  Result<TrackFit> fit =
      FitTrack(samples, scene.frames.rate_hz, scene.current.first_frame, RefitOptions(options));
  if (!fit.ok()) {
    return Status(fit.status().code(),
                  "remove_samples: marker '" + name + "': " + fit.status().message());
  }
  if (inside && done->filled_by.empty())
    done->filled_by = fit->pieces.size() > 1 ? "left as a gap" : "bridged by the fit";
  // Frames the removal left on their own (a sample with no neighbour within the fit's
  // max_gap_s makes no motion): they become gaps too, and the warning says so.
  int64_t alone = 0, first_alone = -1;
  for (int64_t i = rows.rows.first; i <= rows.rows.last; ++i) {
    if (!samples.IsValid(i)) continue;
    const bool covered =
        std::any_of(fit->pieces.begin(), fit->pieces.end(),
                    [&](const FitPiece& f) { return i >= f.rows.first && i <= f.rows.last; });
    if (covered) continue;
    if (first_alone < 0) first_alone = i;
    ++alone;
  }
  if (alone > 0) {
    warnings->push_back("remove_samples: marker '" + name + "': " + std::to_string(alone) +
                        (alone == 1 ? " frame left on its own" : " frames left on their own") +
                        " by the removal (from frame " +
                        std::to_string(first_alone + scene.number0) + ") make" +
                        (alone == 1 ? "s" : "") + " no motion: written as gaps");
  }
  for (FitPiece& f : fit->pieces) pieces->push_back(std::move(f.motion));
  return Status::Ok();
}

}  // namespace

Status RemoveSamples(const Edit& edit, const Take& take, std::vector<MarkerMotions>* markers,
                     std::vector<std::string>* warnings, const RemoveSamplesOptions& options,
                     std::vector<RemovedSamples>* report) {
  if (edit.op != EditOp::kRemoveSamples)
    return Status(
        ErrorCode::kInvalidArgument,
        std::string("RemoveSamples takes a remove_samples edit, not ") + EditOpName(edit.op));
  if (Status s = options.Validate(); !s.ok()) return s;
  const int64_t count = GridRows(take, *markers);
  const int64_t number0 = take.frame_number_base + take.first_frame;  // row 0's number
  if (edit.frame_last < edit.frame_first || edit.frame_first < number0 ||
      edit.frame_last > number0 + count - 1) {
    return Status(ErrorCode::kInvalidArgument,
                  "remove_samples: 'frames' " + Span(edit.frame_first, edit.frame_last) +
                      " are not within the take's frames " + Span(number0, number0 + count - 1));
  }
  const FrameRange removed{edit.frame_first - number0, edit.frame_last - number0};
  Result<std::vector<size_t>> named = NamedMarkers(edit, *markers);
  if (!named.ok()) return named.status();
  const RemovalScene scene = SampleScene(take, *markers, *named, count, removed, number0);

  std::vector<std::pair<size_t, std::vector<Motion>>> results;
  for (size_t j : *named) {
    const MarkerMotions& marker = (*markers)[j];
    RemovedSamples done{marker.name, scene.had[j], ""};
    if (scene.had[j] == 0) {
      warnings->push_back("remove_samples: marker '" + marker.name +
                          "' has no position in frames " + Span(edit.frame_first, edit.frame_last) +
                          ": nothing removed");
      if (report != nullptr) report->push_back(done);
      continue;
    }
    std::vector<Motion> pieces;
    for (size_t p = 0; p < marker.pieces.size(); ++p) {
      const PieceRows& rows = scene.sampled[j][p];
      const int64_t lo = std::max(rows.rows.first, removed.first);
      const int64_t hi = std::min(rows.rows.last, removed.last);
      if (rows.rows.size() <= 0 || lo > hi) {  // not touched
        pieces.push_back(marker.pieces[p]);
      } else if (lo == rows.rows.first && hi == rows.rows.last) {  // the whole piece goes
        done.filled_by = "trimmed";
      } else if (Status s = RefitPiece(scene, options, j, rows, lo, hi, &done, &pieces, warnings);
                 !s.ok()) {
        return s;
      }
    }
    if (report != nullptr) report->push_back(done);
    results.emplace_back(j, std::move(pieces));
  }
  for (auto& [j, pieces] : results) (*markers)[j].pieces = std::move(pieces);
  return Status::Ok();
}

Status ApplyTakeEdit(const Edit& edit, const Take& take, std::vector<MarkerMotions>* markers,
                     std::vector<std::string>* warnings, double* duration_change_s,
                     const RemoveSamplesOptions& options) {
  if (edit.op != EditOp::kRemoveSamples)
    return ApplyEdit(edit, take.frame_rate_hz, markers, warnings, duration_change_s);
  if (duration_change_s != nullptr) *duration_change_s = 0.0;
  return RemoveSamples(edit, take, markers, warnings, options);
}

}  // namespace mocap
