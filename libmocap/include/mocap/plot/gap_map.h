// The gap map: a take at a glance, one row per marker and one column per frame (or per
// run of frames where the take is longer than the picture is wide), coloured valid, gap,
// filled or spike. Where a column covers several frames it shows the rarest state among
// them (spike over filled over gap over valid), so that a one-frame gap is never hidden.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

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
  double rate_hz = 0.0;     // for the time axis; 0 labels frames
  int64_t first_frame = 0;  // the file's number of the first frame
  std::string title;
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

GapMap DrawGapMap(const std::vector<GapMapRow>& rows, const GapMapOptions& options);

// Colours of the states.
cv::Scalar CellColour(CellState state);

}  // namespace mocap::plot
