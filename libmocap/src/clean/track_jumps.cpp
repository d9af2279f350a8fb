#include "mocap/clean/track_jumps.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mocap {

Status TrackJumpOptions::Validate() const {
  if (min_rows < 1 || min_rows > 1000)
    return Status(ErrorCode::kInvalidArgument, "track jumps: min_rows must be from 1 to 1000");
  if (join_rows < 0 || join_rows > 100000)
    return Status(ErrorCode::kInvalidArgument, "track jumps: join_rows must be from 0 to 100000");
  return Status::Ok();
}

namespace {

// Each checked marker's misfit at every row (NaN where it cannot be said), by marker. A
// marker off its place is judged again without the triples that hold another marker off
// there (a donor that jumped puts its neighbours off too): off only where one of its other
// triples still says so.
std::vector<std::vector<double>> Misfits(const BodyModel& model, const Take& take,
                                         std::vector<int>* checked) {
  for (const BodyMarker& m : model.markers) {
    if (m.Checked()) checked->push_back(m.track);
  }
  const int64_t frames = take.FrameCount();
  std::vector<std::vector<double>> misfit(checked->size(),
                                          std::vector<double>(static_cast<size_t>(frames)));
  oneapi::tbb::parallel_for(
      oneapi::tbb::blocked_range<int64_t>(0, frames, 64),
      [&](const oneapi::tbb::blocked_range<int64_t>& range) {
        std::vector<char> off(take.tracks.size());
        for (int64_t f = range.begin(); f != range.end(); ++f) {
          const BodyFrame frame = FrameOf(take, f);
          const size_t row = static_cast<size_t>(f);
          std::fill(off.begin(), off.end(), 0);
          bool any = false;
          for (size_t i = 0; i < checked->size(); ++i) {
            const BodyMarker& m = *model.Of(static_cast<size_t>((*checked)[i]));
            misfit[i][row] = BodyMisfit(m, frame);
            if (misfit[i][row] > m.tolerance_mm) off[static_cast<size_t>(m.track)] = any = true;
          }
          if (!any) continue;
          // The furthest off first: each is judged without the triples of those found off
          // before it; with none left it is not off.
          std::vector<size_t> order;
          for (size_t i = 0; i < checked->size(); ++i) {
            if (off[static_cast<size_t>((*checked)[i])]) order.push_back(i);
          }
          auto share = [&](size_t i) {
            return misfit[i][row] / model.Of(static_cast<size_t>((*checked)[i]))->tolerance_mm;
          };
          std::stable_sort(order.begin(), order.end(),
                           [&](size_t a, size_t b) { return share(a) > share(b); });
          std::fill(off.begin(), off.end(), 0);
          for (size_t i : order) {
            const BodyMarker& m = *model.Of(static_cast<size_t>((*checked)[i]));
            const double again = BodyMisfitWithout(m, frame, off);
            misfit[i][row] = std::isfinite(again) ? again : 0.0;
            if (misfit[i][row] > m.tolerance_mm) off[static_cast<size_t>(m.track)] = 1;
          }
        }
      });
  return misfit;
}

// The runs of at least min_rows rows off the marker's place, joined into jumps.
std::vector<TrackJump> JumpsOf(int track, const std::vector<double>& misfit, double tolerance,
                               const TrackJumpOptions& o) {
  std::vector<TrackJump> jumps;
  const int64_t frames = static_cast<int64_t>(misfit.size());
  for (int64_t f = 0; f < frames;) {
    if (!(misfit[static_cast<size_t>(f)] > tolerance)) {
      ++f;
      continue;
    }
    int64_t last = f;
    double worst = 0.0;
    while (last + 1 < frames && misfit[static_cast<size_t>(last + 1)] > tolerance) ++last;
    for (int64_t r = f; r <= last; ++r) worst = std::max(worst, misfit[static_cast<size_t>(r)]);
    // A jump starts or ends with a step (the marker is at home the row before or after),
    // or at a gap; a marker that drifts off its place (soft tissue, a donor's own motion)
    // does not.
    const double step = 0.5 * tolerance;
    auto at = [&](int64_t r) { return misfit[static_cast<size_t>(r)]; };
    const bool step_in = f == 0 || !std::isfinite(at(f - 1)) || at(f) - at(f - 1) > step;
    const bool step_out =
        last + 1 == frames || !std::isfinite(at(last + 1)) || at(last) - at(last + 1) > step;
    if (last - f + 1 >= o.min_rows && (step_in || step_out)) {
      if (!jumps.empty() && f - jumps.back().rows.last - 1 <= o.join_rows) {
        jumps.back().rows.last = last;
      } else {
        jumps.push_back({track, {f, last}, 0, 0.0});
      }
      jumps.back().rows_cut += last - f + 1;
      jumps.back().max_off_mm = std::max(jumps.back().max_off_mm, worst);
    }
    f = last + 1;
  }
  return jumps;
}

// Where triple t puts the marker at row r, when none of its donors is cut there.
Eigen::Vector3d TriplePlaceAt(const BodyTriple& t, const Take& source,
                              const std::vector<std::vector<char>>& cut, int64_t r) {
  for (int k : {t.a, t.b, t.c}) {
    const std::vector<char>& rows = cut[static_cast<size_t>(k)];
    if (!rows.empty() && rows[static_cast<size_t>(r)])
      return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  return TriplePlace(t, FrameOf(source, r));
}

// The marker's offset from triple t's place at row r; false when either is unknown.
bool OffsetAt(const BodyMarker& m, const BodyTriple& t, const Take& source,
              const std::vector<std::vector<char>>& cut, int64_t r, Eigen::Vector3d* offset) {
  if (r < 0 || r >= source.FrameCount()) return false;
  const Eigen::Vector3d x = source.tracks[static_cast<size_t>(m.track)].positions_mm.row(r);
  const Eigen::Vector3d place = TriplePlaceAt(t, source, cut, r);
  if (!x.allFinite() || !place.allFinite()) return false;
  *offset = x - place;
  return true;
}

// A run of cut rows put where one triple places the marker, plus the marker's own offset
// from that place just before and just after the run, blended across it (so it meets its
// kept samples without a step). The triple is the one that places the marker best next to
// the run and can say at every row of it; false (the rows left as they are) when none
// places it within its tolerance at both ends: the donors cannot say where it belongs.
bool PlaceRun(const BodyMarker& m, const Take& source, const std::vector<std::vector<char>>& cut,
              const FrameRange& run, Take* take) {
  const BodyTriple* best = nullptr;
  Eigen::Vector3d best_before, best_after;
  double best_off = std::numeric_limits<double>::infinity();
  for (const BodyTriple& t : m.triples) {
    Eigen::Vector3d before, after;
    const bool has_before = OffsetAt(m, t, source, cut, run.first - 1, &before);
    const bool has_after = OffsetAt(m, t, source, cut, run.last + 1, &after);
    if (!has_before && !has_after) continue;
    if (!has_before) before = after;
    if (!has_after) after = before;
    bool says = true;
    for (int64_t r = run.first; r <= run.last && says; ++r)
      says = TriplePlaceAt(t, source, cut, r).allFinite();
    const double off = before.norm() + after.norm();
    if (says && off < best_off) best = &t, best_off = off, best_before = before, best_after = after;
  }
  const double home = m.tolerance_mm;
  if (best == nullptr || !(best_before.norm() <= home) || !(best_after.norm() <= home))
    return false;
  Track& track = take->tracks[static_cast<size_t>(m.track)];
  for (int64_t r = run.first; r <= run.last; ++r) {
    const double w = static_cast<double>(r - run.first + 1) / static_cast<double>(run.size() + 1);
    const Eigen::Vector3d place = TriplePlaceAt(*best, source, cut, r);
    track.positions_mm.row(r) = (place + (1.0 - w) * best_before + w * best_after).transpose();
    if (track.residuals.size() == track.FrameCount()) track.residuals[r] = 0.0;
  }
  return true;
}

}  // namespace

std::vector<TrackJump> CutTrackJumps(const BodyModel& model, const TrackJumpOptions& options,
                                     Take* take) {
  std::vector<TrackJump> all;
  if (!options.enabled || take->FrameCount() == 0) return all;
  std::vector<int> checked;
  const std::vector<std::vector<double>> misfit = Misfits(model, *take, &checked);
  // Per track, the rows cut.
  std::vector<std::vector<char>> cut(take->tracks.size());
  for (size_t i = 0; i < checked.size(); ++i) {
    const BodyMarker& m = *model.Of(static_cast<size_t>(checked[i]));
    for (const TrackJump& j : JumpsOf(m.track, misfit[i], m.tolerance_mm, options)) {
      std::vector<char>& rows = cut[static_cast<size_t>(m.track)];
      rows.resize(static_cast<size_t>(take->FrameCount()));
      for (int64_t r = j.rows.first; r <= j.rows.last; ++r)
        rows[static_cast<size_t>(r)] = misfit[i][static_cast<size_t>(r)] > m.tolerance_mm;
      all.push_back(j);
    }
  }
  const Take source = *take;
  std::vector<TrackJump> placed;
  for (TrackJump j : all) {
    const std::vector<char>& rows = cut[static_cast<size_t>(j.track)];
    FrameRange done{0, -1};
    j.rows_cut = 0;
    for (int64_t r = j.rows.first; r <= j.rows.last; ++r) {
      if (!rows[static_cast<size_t>(r)]) continue;  // kept
      int64_t last = r;
      while (last + 1 <= j.rows.last && rows[static_cast<size_t>(last + 1)]) ++last;
      if (PlaceRun(*model.Of(static_cast<size_t>(j.track)), source, cut, {r, last}, take)) {
        if (j.rows_cut == 0) done.first = r;
        done.last = last;
        j.rows_cut += last - r + 1;
      }
      r = last;
    }
    if (j.rows_cut == 0) continue;
    j.rows = done;
    placed.push_back(j);
  }
  all = std::move(placed);
  std::stable_sort(all.begin(), all.end(),
                   [](const TrackJump& a, const TrackJump& b) { return a.track < b.track; });
  return all;
}

}  // namespace mocap
