#include "internal/body_repair.h"

#include <cstdio>
#include <string>
#include <utility>

namespace mocap::internal {

namespace {

std::string FramesText(const Take& take, const FrameRange& r) {
  const int64_t base = take.first_frame + take.frame_number_base;
  if (r.first == r.last) return "frame " + std::to_string(base + r.first);
  return "frames " + std::to_string(base + r.first) + "-" + std::to_string(base + r.last);
}

CleanWarning SwapWarning(const Take& take, const SwapRepair& s) {
  auto name = [&](size_t i) { return take.tracks[static_cast<size_t>(s.tracks[i])].name; };
  const std::string frames = FramesText(take, s.rows);
  std::string text;
  if (s.kind == SwapKind::kPair) {
    text = name(0) + " and " + name(1) + " swapped at " + frames + "; relabelled back";
  } else if (s.kind == SwapKind::kCycle) {
    text = name(0) + ", " + name(1) + " and " + name(2) + " swapped in a cycle at " + frames +
           " (" + name(0) + " held " + name(1) + "'s sample, " + name(1) + " " + name(2) + "'s, " +
           name(2) + " " + name(0) + "'s); relabelled back";
  } else {
    text = name(0) + " held the sample of " + name(1) + " (missing there) at " + frames +
           "; given back to " + name(1) + ", " + name(0) + " left as a gap there";
  }
  return {name(0), CleanWarningKind::kSwap, std::move(text), s.rows};
}

CleanWarning JumpWarning(const Take& take, const TrackJump& j) {
  const std::string& name = take.tracks[static_cast<size_t>(j.track)].name;
  char off[32];
  std::snprintf(off, sizeof(off), "%.0f", j.max_off_mm);
  return {name, CleanWarningKind::kTrackJump,
          "left its segment at " + FramesText(take, j.rows) + " (up to " + off +
              " mm from where its donors put it); " + std::to_string(j.rows_cut) +
              " frames cut and put where its donors place them",
          j.rows};
}

}  // namespace

Status RepairBody(const Take& input, const CleanOptions& options, Take* repaired,
                  CleanReport* report) {
  if (!options.swaps.enabled && !options.track_jumps.enabled) return Status::Ok();
  Result<BodyModel> model = BuildBodyModel(input, options.body);
  if (!model.ok()) return model.status();
  report->body = std::move(*model);
  report->swaps = RepairSwaps(report->body, options.swaps, repaired);
  report->track_jumps = CutTrackJumps(report->body, options.track_jumps, repaired);
  for (const SwapRepair& s : report->swaps) {
    ++report->swap_count;
    report->swapped_rows += s.rows.size() * static_cast<int64_t>(s.tracks.size());
    report->warnings.push_back(SwapWarning(input, s));
  }
  for (const TrackJump& j : report->track_jumps) {
    ++report->track_jump_count;
    report->jump_rows_cut += j.rows_cut;
    report->warnings.push_back(JumpWarning(input, j));
  }
  return Status::Ok();
}

}  // namespace mocap::internal
