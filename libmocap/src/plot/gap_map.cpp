#include "mocap/plot/gap_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "mocap/plot/chart.h"
#include "mocap/plot/palette.h"
#include "option_checks.h"

namespace mocap::plot {

cv::Scalar CellColour(CellState s) {
  switch (s) {
    case CellState::kValid:
      return cv::Scalar(240, 215, 170);  // light blue
    case CellState::kGap:
      return kBlack;
    case CellState::kFilled:
      return kOrange;
    case CellState::kOutlier:
      return kVermillion;
    case CellState::kFilledRigid:
      return kReddishPurple;
  }
  return kWhite;
}

namespace {
// Which state a column shows when its frames differ: the rarest (a spike over a fill over
// a gap over valid frames).
int Rarity(CellState s) {
  switch (s) {
    case CellState::kValid:
      return 0;
    case CellState::kGap:
      return 1;
    case CellState::kFilled:
      return 2;
    case CellState::kFilledRigid:
      return 2;
    case CellState::kOutlier:
      return 3;
  }
  return 0;
}

constexpr int kTop = 50, kBottom = 60, kRight = 20;  // around the cells (px)

// Marker k's row of cells and its name.
void DrawRow(const GapMapRow& row, size_t k, const GapMapOptions& o, GapMap* out) {
  const int columns = out->area.width;
  const int y0 = out->area.y + static_cast<int>(k) * o.row_height_px;
  // The rarest state of the frames each column covers.
  std::vector<uint8_t> column(static_cast<size_t>(columns), 0);
  std::vector<char> any(static_cast<size_t>(columns), 0);
  for (int64_t f = 0; f < static_cast<int64_t>(row.cells.size()); ++f) {
    const int c = std::clamp(out->Column(f) - out->area.x, 0, columns - 1);
    const CellState cell = row.cells[static_cast<size_t>(f)];
    if (Rarity(cell) > Rarity(static_cast<CellState>(column[static_cast<size_t>(c)])))
      column[static_cast<size_t>(c)] = static_cast<uint8_t>(cell);
    any[static_cast<size_t>(c)] = 1;
  }
  // A frame narrower than a pixel still gets its column; a frame wider fills its span.
  for (int c = 0; c < columns; ++c) {
    if (!any[static_cast<size_t>(c)]) {
      const int64_t f =
          static_cast<int64_t>(std::floor((c + 0.5) * static_cast<double>(out->frames) / columns));
      if (f < static_cast<int64_t>(row.cells.size()))
        column[static_cast<size_t>(c)] = static_cast<uint8_t>(row.cells[static_cast<size_t>(f)]);
      else
        continue;
    }
    cv::rectangle(out->image, cv::Point(out->area.x + c, y0),
                  cv::Point(out->area.x + c, y0 + o.row_height_px - 2),
                  CellColour(static_cast<CellState>(column[static_cast<size_t>(c)])), cv::FILLED);
  }
  DrawText(out->image, row.name.substr(0, 22),
           {static_cast<double>(o.label_width_px - 8), y0 + o.row_height_px - 3.0}, 0.35, kBlack,
           1);
}

// The frame (or time) axis under the cells.
void DrawFrameAxis(const GapMapOptions& o, GapMap* out) {
  const cv::Rect& area = out->area;
  Chart axis;
  axis.area = area;
  axis.x0 = 0;
  axis.x1 = static_cast<double>(std::max<int64_t>(1, out->frames));
  const bool seconds = o.rate_hz.has_value();
  const double scale = seconds ? 1.0 / *o.rate_hz : 1.0;
  for (double v : NiceTicks(0.0, axis.x1 * scale, 8)) {
    const double x = area.x + v / scale / axis.x1 * area.width;
    DrawPolyline(out->image,
                 {{x, static_cast<double>(area.y + area.height)}, {x, area.y + area.height + 5.0}},
                 kBlack, 1);
    char text[32];
    std::snprintf(text, sizeof(text), seconds ? "%.3g" : "%.0f",
                  seconds ? v : v + static_cast<double>(o.first_frame));
    DrawText(out->image, text, {x, area.y + area.height + 20.0}, 0.4, kBlack, 0);
  }
  DrawText(out->image, seconds ? "time (s)" : "frame",
           {area.x + 0.5 * area.width, area.y + area.height + 42.0}, 0.45, kBlack, 0);
}

// Key.
void DrawKey(GapMap* out) {
  const char* names[] = {"valid", "gap", "filled (space-time)", "spike removed", "filled (rigid)"};
  // Each entry as wide as its text, the gaps between them shared out over the width (at
  // most 60 px each), so the key fits a narrow picture too.
  double widths[5], total = 0.0;
  for (int s = 0; s < 5; ++s) {
    int baseline = 0;
    widths[s] =
        16.0 + cv::getTextSize(names[s], cv::FONT_HERSHEY_SIMPLEX, 0.38, 1, &baseline).width;
    total += widths[s];
  }
  const double room = static_cast<double>(out->image.cols - out->area.x) - 8.0;
  const double gap = std::clamp((room - total) / 4.0, 8.0, 60.0);
  double x = out->area.x;
  for (int s = 0; s < 5; ++s) {
    cv::rectangle(out->image, cv::Rect(static_cast<int>(x), 32, 12, 10),
                  CellColour(static_cast<CellState>(s)), cv::FILLED);
    DrawText(out->image, names[s], {x + 16, 41.0}, 0.38, kBlack, -1);
    x += widths[s] + gap;
  }
}

}  // namespace

Status GapMapOptions::Validate() const {
  using namespace internal;
  return FirstError({
      CheckInt("GapMapOptions::label_width_px", label_width_px, 0, kMaxPictureSidePx),
      CheckInt("GapMapOptions::width_px", width_px, std::max(0, label_width_px) + kRight + 1,
               kMaxPictureSidePx),
      CheckInt("GapMapOptions::row_height_px", row_height_px, 2, kMaxPictureSidePx),
      rate_hz ? CheckPositive("GapMapOptions::rate_hz", *rate_hz,
                              std::numeric_limits<double>::max(), "label frames")
              : Status::Ok(),
  });
}

int GapMap::Column(int64_t f) const {
  return area.x + static_cast<int>(std::floor((static_cast<double>(f) + 0.5) * area.width /
                                              std::max<int64_t>(1, frames)));
}

int GapMap::Row(int k) const { return area.y + k * row_height_px + row_height_px / 2 - 1; }

Result<GapMap> DrawGapMap(const std::vector<GapMapRow>& rows, const GapMapOptions& o) {
  if (Status s = o.Validate(); !s.ok()) return s;
  GapMap out;
  out.row_height_px = o.row_height_px;
  for (const GapMapRow& r : rows)
    out.frames = std::max<int64_t>(out.frames, static_cast<int64_t>(r.cells.size()));
  const int height =
      kTop + kBottom + o.row_height_px * static_cast<int>(std::max<size_t>(1, rows.size()));
  out.image = cv::Mat(height, o.width_px, CV_8UC3, kWhite);
  out.area = cv::Rect(o.label_width_px, kTop, o.width_px - o.label_width_px - kRight,
                      o.row_height_px * static_cast<int>(rows.size()));
  for (size_t k = 0; k < rows.size(); ++k) DrawRow(rows[k], k, o, &out);
  DrawFrameAxis(o, &out);
  DrawText(out.image, o.title, {out.area.x + 0.5 * out.area.width, 24.0}, 0.55, kBlack, 0);
  DrawKey(&out);
  return out;
}

}  // namespace mocap::plot
