// What a picture set shows of an edit list (plots.h): the part of the request the program
// fills in itself, without the drawing plugin.
#include <cmath>

#include "plots.h"

namespace mocap::tool {

void MarkLastEdit(const std::vector<Edit>& edits, const Take& take, PlotRequest* request) {
  if (edits.empty()) return;
  const Edit& last = edits.back();
  request->edit_range = last.range;
  if (last.op == EditOp::kRemoveSamples) {
    const double base = static_cast<double>(take.frame_number_base);
    const double first = static_cast<double>(last.frame_first) - base;
    const double end = static_cast<double>(last.frame_last) - base;
    request->edit_range = TimeRange{(first - (first == end ? 1.0 : 0.0)) / take.frame_rate_hz,
                                    (end + (first == end ? 1.0 : 0.0)) / take.frame_rate_hz};
  }
  request->edit_time_s =
      std::isfinite(last.time_s) ? last.time_s : 0.5 * (last.range.start_s + last.range.end_s);
  if (request->current_time_s < 0.0) request->current_time_s = request->edit_time_s;
  if (request->markers.empty()) request->markers = last.markers;
}

}  // namespace mocap::tool
