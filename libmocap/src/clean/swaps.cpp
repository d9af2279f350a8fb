#include "mocap/clean/swaps.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace mocap {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One relabelling in one row: `to[i]` takes the sample `from[i]` held (a NaN sample for a
// marker that gives its sample away to a missing one).
struct Relabel {
  SwapKind kind = SwapKind::kPair;
  std::vector<int> tracks;
  double score = 0.0;  // the moved markers' misfits after, in shares of their tolerances
  bool operator==(const Relabel& o) const { return kind == o.kind && tracks == o.tracks; }
};

// The frame with the relabelling applied.
BodyFrame Apply(const Relabel& r, BodyFrame f) {
  const std::vector<int>& t = r.tracks;
  auto at = [&](int k) -> Eigen::Vector3d& { return f[static_cast<size_t>(k)]; };
  if (r.kind == SwapKind::kPair) {
    std::swap(at(t[0]), at(t[1]));
  } else if (r.kind == SwapKind::kWithGap) {
    at(t[1]) = at(t[0]);
    at(t[0]).setConstant(kNaN);
  } else {
    const Eigen::Vector3d a = at(t[0]), b = at(t[1]), c = at(t[2]);
    at(t[1]) = a, at(t[2]) = b, at(t[0]) = c;
  }
  return f;
}

// Whether every marker the relabelling gives a sample to lands clearly home; its score.
bool LandsHome(const BodyModel& model, const SwapOptions& o, const BodyFrame& frame, Relabel* r) {
  const BodyFrame after = Apply(*r, frame);
  r->score = 0.0;
  const size_t first = r->kind == SwapKind::kWithGap ? 1 : 0;
  for (size_t i = first; i < r->tracks.size(); ++i) {
    const BodyMarker& m = *model.Of(static_cast<size_t>(r->tracks[i]));
    const double e = BodyMisfit(m, after);
    if (!(e <= o.fit_share * m.tolerance_mm)) return false;
    r->score += e / m.tolerance_mm;
  }
  return true;
}

// Whether the marker is off its place in the frame: further than its tolerance, or seen
// with its donors seen but none of its triples holding its shape (a swapped donor).
bool Off(const BodyMarker& m, const BodyFrame& frame, double misfit) {
  if (!frame[static_cast<size_t>(m.track)].allFinite()) return false;
  if (std::isfinite(misfit)) return misfit > m.tolerance_mm;
  for (const BodyTriple& t : m.triples) {
    if (frame[static_cast<size_t>(t.a)].allFinite() &&
        frame[static_cast<size_t>(t.b)].allFinite() && frame[static_cast<size_t>(t.c)].allFinite())
      return true;
  }
  return false;
}

// The relabellings that fit one row best, none sharing a marker.
std::vector<Relabel> RowRelabels(const BodyModel& model, const SwapOptions& o,
                                 const BodyFrame& frame) {
  std::vector<int> off, missing;
  std::vector<double> misfit(frame.size(), kNaN);
  for (const BodyMarker& m : model.markers) {
    if (!m.Checked()) continue;
    misfit[static_cast<size_t>(m.track)] = BodyMisfit(m, frame);
    if (Off(m, frame, misfit[static_cast<size_t>(m.track)])) off.push_back(m.track);
    if (!frame[static_cast<size_t>(m.track)].allFinite()) missing.push_back(m.track);
  }
  std::vector<Relabel> found;
  if (off.empty()) return found;
  auto consider = [&](Relabel r) {
    if (LandsHome(model, o, frame, &r)) found.push_back(std::move(r));
  };
  for (size_t i = 0; i < off.size(); ++i) {
    for (size_t j = i + 1; j < off.size(); ++j) consider({SwapKind::kPair, {off[i], off[j]}});
    // A sample far from its marker's place (not only a donor's doubt) may be a missing
    // marker's.
    if (std::isfinite(misfit[static_cast<size_t>(off[i])])) {
      for (int g : missing) consider({SwapKind::kWithGap, {off[i], g}});
    }
  }
  if (off.size() >= 3 && static_cast<int>(off.size()) <= o.max_cycle_candidates) {
    for (size_t i = 0; i < off.size(); ++i) {
      for (size_t j = 0; j < off.size(); ++j) {
        for (size_t k = 0; k < off.size(); ++k) {
          if (j <= i || k <= i || j == k) continue;  // each cycle once, from its least track
          consider({SwapKind::kCycle, {off[i], off[j], off[k]}});
        }
      }
    }
  }
  // The clearest first (pairs before cycles at a tie), none sharing a marker.
  std::stable_sort(found.begin(), found.end(), [](const Relabel& a, const Relabel& b) {
    return a.score / static_cast<double>(a.tracks.size()) <
           b.score / static_cast<double>(b.tracks.size());
  });
  std::vector<Relabel> chosen;
  std::vector<int> used;
  for (Relabel& r : found) {
    const bool clash = std::any_of(r.tracks.begin(), r.tracks.end(), [&](int t) {
      return std::find(used.begin(), used.end(), t) != used.end();
    });
    if (clash) continue;
    used.insert(used.end(), r.tracks.begin(), r.tracks.end());
    chosen.push_back(std::move(r));
  }
  return chosen;
}

// Moves row `row` of track `from` to track `to` in a copy of the take's rows (`source`).
void MoveRow(const Take& source, int from, int to, int64_t row, Take* take) {
  const Track& s = source.tracks[static_cast<size_t>(from)];
  Track& d = take->tracks[static_cast<size_t>(to)];
  d.positions_mm.row(row) = s.positions_mm.row(row);
  if (d.residuals.size() == d.FrameCount() && s.residuals.size() == s.FrameCount())
    d.residuals[row] = s.residuals[row];
  if (take->c3d && source.c3d) {
    auto& masks = take->c3d->camera_masks;
    const auto cols = static_cast<Eigen::Index>(take->tracks.size());
    if (masks.rows() == take->FrameCount() && masks.cols() == cols)
      masks(row, to) = source.c3d->camera_masks(row, from);
  }
}

void ClearRow(int track, int64_t row, Take* take) {
  Track& t = take->tracks[static_cast<size_t>(track)];
  t.positions_mm.row(row).setConstant(kNaN);
  if (t.residuals.size() == t.FrameCount()) t.residuals[row] = -1.0;
  if (take->c3d) {
    auto& masks = take->c3d->camera_masks;
    if (masks.rows() == take->FrameCount() &&
        masks.cols() == static_cast<Eigen::Index>(take->tracks.size()))
      masks(row, track) = 0;
  }
}

void ApplyToTake(const Relabel& r, int64_t row, const Take& source, Take* take) {
  const std::vector<int>& t = r.tracks;
  if (r.kind == SwapKind::kPair) {
    MoveRow(source, t[0], t[1], row, take);
    MoveRow(source, t[1], t[0], row, take);
  } else if (r.kind == SwapKind::kWithGap) {
    MoveRow(source, t[0], t[1], row, take);
    ClearRow(t[0], row, take);
  } else {
    MoveRow(source, t[0], t[1], row, take);
    MoveRow(source, t[1], t[2], row, take);
    MoveRow(source, t[2], t[0], row, take);
  }
}

// Whether, in the frame, the pair's exchange is the likelier labelling: both land within
// their tolerances after it and their misfits sum less than before (a side that cannot be
// said before counts as off).
bool ExchangeBetter(const BodyModel& model, const BodyFrame& frame, const Relabel& r) {
  const BodyFrame after = Apply(r, frame);
  double before_sum = 0.0, after_sum = 0.0;
  for (int t : r.tracks) {
    const BodyMarker& m = *model.Of(static_cast<size_t>(t));
    const double e = BodyMisfit(m, after), b = BodyMisfit(m, frame);
    if (!(e <= m.tolerance_mm)) return false;
    after_sum += e / m.tolerance_mm;
    before_sum += std::isfinite(b) ? b / m.tolerance_mm : 1.0;
  }
  return after_sum < before_sum;
}

bool Touches(const std::vector<Relabel>& row, const Relabel& r) {
  for (const Relabel& x : row) {
    for (int t : x.tracks) {
      if (std::find(r.tracks.begin(), r.tracks.end(), t) != r.tracks.end()) return true;
    }
  }
  return false;
}

// A pair's stretch also takes the rows next to it where its exchange is the likelier
// labelling without being clearly home (a donor missing, soft tissue): the swap's edges and
// the rows it was not sure of in between.
void ExtendStretches(const BodyModel& model, const Take& take,
                     std::vector<std::vector<Relabel>>* per_row) {
  const int64_t frames = static_cast<int64_t>(per_row->size());
  for (int pass = 0; pass < 2; ++pass) {
    for (int64_t f = 0; f < frames; ++f) {
      for (size_t i = 0; i < (*per_row)[static_cast<size_t>(f)].size(); ++i) {
        const Relabel r = (*per_row)[static_cast<size_t>(f)][i];
        if (r.kind != SwapKind::kPair) continue;
        const int64_t step = pass == 0 ? 1 : -1;
        for (int64_t g = f + step; g >= 0 && g < frames; g += step) {
          std::vector<Relabel>& row = (*per_row)[static_cast<size_t>(g)];
          if (std::find(row.begin(), row.end(), r) != row.end()) break;
          if (Touches(row, r) || !ExchangeBetter(model, FrameOf(take, g), r)) break;
          row.push_back(r);
        }
      }
    }
  }
}

}  // namespace

Status SwapOptions::Validate() const {
  if (!(fit_share > 0.0 && fit_share <= 1.0))
    return Status(ErrorCode::kInvalidArgument, "swaps: fit_share must be in (0, 1]");
  if (min_gap_rows < 1 || min_gap_rows > 1000)
    return Status(ErrorCode::kInvalidArgument, "swaps: min_gap_rows must be from 1 to 1000");
  if (max_cycle_candidates < 0 || max_cycle_candidates > 64)
    return Status(ErrorCode::kInvalidArgument, "swaps: max_cycle_candidates must be from 0 to 64");
  return Status::Ok();
}

std::vector<SwapRepair> RepairSwaps(const BodyModel& model, const SwapOptions& options,
                                    Take* take) {
  std::vector<SwapRepair> repairs;
  const int64_t frames = take->FrameCount();
  if (!options.enabled || frames == 0) return repairs;
  std::vector<std::vector<Relabel>> per_row(static_cast<size_t>(frames));
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<int64_t>(0, frames, 64),
                            [&](const oneapi::tbb::blocked_range<int64_t>& range) {
                              for (int64_t f = range.begin(); f != range.end(); ++f)
                                per_row[static_cast<size_t>(f)] =
                                    RowRelabels(model, options, FrameOf(*take, f));
                            });
  ExtendStretches(model, *take, &per_row);
  // Open stretches: a relabelling seen in the previous row continues.
  std::vector<size_t> open;
  for (int64_t f = 0; f < frames; ++f) {
    std::vector<size_t> still;
    for (const Relabel& r : per_row[static_cast<size_t>(f)]) {
      size_t at = repairs.size();
      for (size_t i : open) {
        if (repairs[i].kind == r.kind && repairs[i].tracks == r.tracks) at = i;
      }
      if (at == repairs.size()) repairs.push_back({r.kind, r.tracks, {f, f}});
      repairs[at].rows.last = f;
      still.push_back(at);
    }
    open = std::move(still);
  }
  // A sample given to a missing marker over fewer than min_gap_rows rows is left alone.
  repairs.erase(std::remove_if(repairs.begin(), repairs.end(),
                               [&](const SwapRepair& r) {
                                 return r.kind == SwapKind::kWithGap &&
                                        r.rows.size() < options.min_gap_rows;
                               }),
                repairs.end());
  const Take source = *take;
  for (const SwapRepair& r : repairs) {
    for (int64_t f = r.rows.first; f <= r.rows.last; ++f)
      ApplyToTake({r.kind, r.tracks, 0.0}, f, source, take);
  }
  std::stable_sort(repairs.begin(), repairs.end(), [](const SwapRepair& a, const SwapRepair& b) {
    return a.rows.first < b.rows.first;
  });
  return repairs;
}

}  // namespace mocap
