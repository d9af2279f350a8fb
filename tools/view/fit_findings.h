// What the fit found in each marker's capture, which the viewer marks and lists as its
// warnings: the capture's gaps (rows with no sample) that the fit bridged inside one of its
// pieces (there the path drawn is invented: a fill), the gaps that end a piece (longer than
// --max-gap-s: the motion stops there), and the rows it removed as spikes
// (TrackFit::outliers). All of it is in the capture's rows (row 0 the take's first frame)
// and stays there whatever the edits do: an edit moves and retimes the motions, not the
// capture, so the marks are drawn by the capture's frames (the rule is in docs/commands.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mocap/edit/edit_list.h"
#include "mocap/fit/fit.h"
#include "mocap/plot/gap_map.h"
#include "mocap/take/take.h"

namespace mocap::view {

struct MarkerFindings {
  std::vector<FrameRange> filled;     // gaps inside a piece: bridged by the fit
  std::vector<FrameRange> long_gaps;  // rows after a piece's end that no piece covers
  std::vector<int64_t> spikes;        // rows removed as spikes, sorted
};

// The findings of the fit of every marker (fitted[k]: the k-th marker track of `take`, as
// the fit made it, before any edit), with the options it was fitted with. The spikes are
// FindSpikes' (the first step of FitTrack, so the very rows FitTrack left out); a piece
// covers the rows from its start time to its end time.
std::vector<MarkerFindings> FindFitFindings(const Take& take,
                                            const std::vector<MarkerMotions>& fitted,
                                            const FitOptions& options);

// Marker k's rows as the gap map colours them: valid, gap (not bridged), filled (bridged)
// or spike (kOutlier). `track` is the k-th marker track.
std::vector<plot::CellState> FindingCells(const Track& track, const MarkerFindings& findings);

// One warning of the timeline: a spike removed, a gap filled (at its first row) or a long
// gap (at the last row of the piece it ends).
enum class WarningKind { kSpike, kFill, kLongGap };
const char* WarningKindName(WarningKind kind);  // "spike", "fill", "long_gap"

struct Warning {
  int64_t frame = 0;  // the file's numbering (first_frame + row)
  size_t marker = 0;  // the marker index (Document::markers())
  WarningKind kind = WarningKind::kSpike;
  int64_t rows = 1;  // the gap's length in frames (1 for a spike)
};

// Every warning, ordered by frame, then marker, then kind.
std::vector<Warning> WarningsOf(const Take& take, const std::vector<MarkerFindings>& findings);

// The status line's words for a warning: "spike removed: LFHD frame 120", "gap filled:
// TOOL frames 172-189 (18 frames, the path there is invented)", "long gap: RHAND's motion
// stops after frame 479 (90 frames not bridged)".
// Frames as the file numbers them (`number_base`: Take::frame_number_base).
std::string WarningText(const Warning& warning, const std::string& marker_name,
                        int64_t number_base);

}  // namespace mocap::view
