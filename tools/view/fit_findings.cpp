#include "fit_findings.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <tuple>

namespace mocap::view {
namespace {

// The take's rows a fitted piece covers: FitTrack starts and ends it at sample rows, at
// (first_frame + row) / rate.
FrameRange RowsOf(const Motion& piece, const Take& take) {
  const auto row = [&](double t) {
    return static_cast<int64_t>(std::llround(t * take.frame_rate_hz)) - take.first_frame;
  };
  return FrameRange{row(piece.StartTime()), row(piece.EndTime())};
}

MarkerFindings FindingsOf(const Track& track, const MarkerMotions& fitted, const Take& take,
                          const FitOptions& options) {
  MarkerFindings f;
  f.spikes = FindSpikes(track, options).outliers;
  std::sort(f.spikes.begin(), f.spikes.end());
  const int64_t n = track.FrameCount();
  std::vector<FrameRange> pieces;
  for (const Motion& p : fitted.pieces) pieces.push_back(RowsOf(p, take));
  for (size_t i = 0; i < pieces.size(); ++i) {
    // Runs of gap rows strictly inside the piece: bridged.
    for (int64_t r = pieces[i].first + 1; r < pieces[i].last; ++r) {
      if (track.IsValid(r)) continue;
      FrameRange run{r, r};
      while (run.last + 1 < pieces[i].last && !track.IsValid(run.last + 1)) ++run.last;
      f.filled.push_back(run);
      r = run.last;
    }
    // After its end, up to the next piece or the take's end: not bridged.
    const int64_t next = i + 1 < pieces.size() ? pieces[i + 1].first : n;
    if (pieces[i].last + 1 < next) f.long_gaps.push_back({pieces[i].last + 1, next - 1});
  }
  return f;
}

}  // namespace

std::vector<MarkerFindings> FindFitFindings(const Take& take,
                                            const std::vector<MarkerMotions>& fitted,
                                            const FitOptions& options) {
  std::vector<MarkerFindings> out;
  size_t k = 0;
  for (const Track& track : take.tracks) {
    if (!track.IsMarker()) continue;
    out.push_back(k < fitted.size() ? FindingsOf(track, fitted[k], take, options)
                                    : MarkerFindings{});
    ++k;
  }
  return out;
}

std::vector<plot::CellState> FindingCells(const Track& track, const MarkerFindings& findings) {
  std::vector<plot::CellState> cells(static_cast<size_t>(track.FrameCount()));
  for (int64_t r = 0; r < track.FrameCount(); ++r)
    cells[static_cast<size_t>(r)] =
        track.IsValid(r) ? plot::CellState::kValid : plot::CellState::kGap;
  for (const FrameRange& g : findings.filled) {
    for (int64_t r = g.first; r <= g.last; ++r)
      cells[static_cast<size_t>(r)] = plot::CellState::kFilled;
  }
  for (int64_t r : findings.spikes) {
    if (r >= 0 && r < track.FrameCount()) cells[static_cast<size_t>(r)] = plot::CellState::kOutlier;
  }
  return cells;
}

const char* WarningKindName(WarningKind kind) {
  switch (kind) {
    case WarningKind::kSpike:
      return "spike";
    case WarningKind::kFill:
      return "fill";
    case WarningKind::kLongGap:
      return "long_gap";
  }
  return "?";
}

std::vector<Warning> WarningsOf(const Take& take, const std::vector<MarkerFindings>& findings) {
  std::vector<Warning> out;
  for (size_t k = 0; k < findings.size(); ++k) {
    const MarkerFindings& f = findings[k];
    for (int64_t r : f.spikes) out.push_back({take.first_frame + r, k, WarningKind::kSpike, 1});
    for (const FrameRange& g : f.filled)
      out.push_back({take.first_frame + g.first, k, WarningKind::kFill, g.size()});
    for (const FrameRange& g : f.long_gaps)
      out.push_back({take.first_frame + g.first - 1, k, WarningKind::kLongGap, g.size()});
  }
  std::sort(out.begin(), out.end(), [](const Warning& a, const Warning& b) {
    return std::make_tuple(a.frame, a.marker, static_cast<int>(a.kind)) <
           std::make_tuple(b.frame, b.marker, static_cast<int>(b.kind));
  });
  return out;
}

std::string WarningText(const Warning& w, const std::string& name, int64_t number_base) {
  const int64_t frame = w.frame + number_base;
  switch (w.kind) {
    case WarningKind::kSpike:
      return fmt::format("spike removed: {} frame {}", name, frame);
    case WarningKind::kFill:
      return fmt::format("gap filled: {} frames {}-{} ({} frames, the path there is invented)",
                         name, frame, frame + w.rows - 1, w.rows);
    case WarningKind::kLongGap:
      return fmt::format("long gap: {}'s motion stops after frame {} ({} frames not bridged)", name,
                         frame, w.rows);
  }
  return "?";
}

}  // namespace mocap::view
