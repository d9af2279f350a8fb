// The gap map: a take at a glance, one row per marker and one column per frame (or per
// run of frames where the take is longer than the picture is wide), coloured valid, gap,
// filled or spike. Where a column covers several frames it shows the rarest state among
// them (spike over filled over gap over valid), so that a one-frame gap is never hidden.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mocap/status.h"

namespace mocap::plot {

// kFilled: a space-time fill; kFilledRigid: carried by rigid partners (fill.h).
enum class CellState : uint8_t {
  kValid = 0,
  kGap = 1,
  kFilled = 2,
  kOutlier = 3,
  kFilledRigid = 4
};

struct GapMapRow {
  std::string name;
  std::vector<CellState> cells;  // one per frame
};

struct GapMapOptions {
  int width_px = 960;
  int row_height_px = 12;
  int label_width_px = 170;
  std::optional<double> rate_hz;  // for the time axis; empty labels frames
  int64_t first_frame = 0;        // the file's number of the first frame
  std::string title;

  // An error naming the first field out of its range: label_width_px in [0, 16384];
  // width_px at most 16384 and wide enough for a column of cells beside the labels and the
  // 20 px right margin (at least label_width_px + 21); row_height_px in [2, 16384] (a row is
  // drawn 1 px shorter than its height); rate_hz, when given, finite and positive.
  Status Validate() const;
};

struct GapMap {
  cv::Mat image;
  cv::Rect area;  // the cells
  int64_t frames = 0;
  int row_height_px = 12;
  // The pixel column that shows frame f (0-based), and the centre row of marker k.
  int Column(int64_t f) const;
  int Row(int k) const;
};

// The picture, or the error of options.Validate().
Result<GapMap> DrawGapMap(const std::vector<GapMapRow>& rows, const GapMapOptions& options);

// Colours of the states.
cv::Scalar CellColour(CellState state);

}  // namespace mocap::plot
