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

// Where the marker's first triple whose donors are seen, hold their shape and are not cut
// themselves in row r puts it; NaN when none can say.
Eigen::Vector3d PlaceWithout(const BodyMarker& m, const BodyFrame& frame,
                             const std::vector<std::vector<char>>& cut, int64_t r) {
  auto is_cut = [&](int k) {
    const std::vector<char>& rows = cut[static_cast<size_t>(k)];
    return !rows.empty() && rows[static_cast<size_t>(r)];
  };
  for (const BodyTriple& t : m.triples) {
    if (is_cut(t.a) || is_cut(t.b) || is_cut(t.c)) continue;
    const Eigen::Vector3d place = TriplePlace(t, frame);
    if (place.allFinite()) return place;
  }
  return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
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
  for (const TrackJump& j : all) {
    Track& t = take->tracks[static_cast<size_t>(j.track)];
    const BodyMarker& m = *model.Of(static_cast<size_t>(j.track));
    for (int64_t r = j.rows.first; r <= j.rows.last; ++r) {
      if (!cut[static_cast<size_t>(j.track)][static_cast<size_t>(r)]) continue;  // kept
      t.positions_mm.row(r) = PlaceWithout(m, FrameOf(source, r), cut, r).transpose();
      if (t.residuals.size() == t.FrameCount()) t.residuals[r] = t.IsValid(r) ? 0.0 : -1.0;
    }
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const TrackJump& a, const TrackJump& b) { return a.track < b.track; });
  return all;
}

}  // namespace mocap
