// The viewer's frame, exactly width x height pixels (ViewerOptions): the scene on top (a
// ground grid, the world axes and the up axis, the selected markers' paths with ticks
// every tick_frames frames drawn across the path and fading ghosts, drawn by the plot
// layer's path view through the viewer's camera; the edit range's green and red bars along
// Q's Frenet normal (range_bars.h); every marker at the current time, the selection
// ringed), a status line, and the timeline
// panel (the fit's warnings as marks over a gap strip of every marker's captured samples,
// bridged gaps and removed spikes; the first selected marker's S(t) and V(t), the edit
// range shaded, the playhead). The selected paths also show the fit's findings
// (fit_findings.h): bridged stretches dashed, removed spikes as vermillion crosses.
// The same pixels go to the window and to --screenshot.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "mocap/plot/chart.h"
#include "mocap/scene/camera.h"
#include "mocap/status.h"
#include "viewer_state.h"

namespace mocap::view {

struct RenderedFrame {
  cv::Mat image;  // 8-bit BGR, options.width_px x options.height_px
  Camera camera;  // the scene's camera (its pixels are the frame's: the scene is on top)
  // The timeline's charts, in the frame's pixels (empty areas when nothing is selected).
  plot::Chart distance, speed;
};

// The colour of marker k (the plot palette's, less the range bars' two) and of the playhead.
cv::Scalar MarkerColour(size_t k);
extern const cv::Scalar kPlayheadColour;

Result<RenderedFrame> RenderFrame(const ViewerState& state);

// The parts, each drawing into the frame (render_scene.cpp, render_panel.cpp).
Status DrawScene(const ViewerState& state, const Camera& camera, cv::Mat* scene);
void DrawStatusLine(const ViewerState& state, cv::Mat* strip);
void DrawTimeline(const ViewerState& state, cv::Mat* frame, RenderedFrame* out);
// Where the timeline's S and V charts lie in the frame, and their axes (time; the first
// selected marker's largest S and V); the time under a pixel of either chart, or nothing
// outside them.
void PlaceTimelineCharts(const ViewerState& state, plot::Chart* distance, plot::Chart* speed);
std::optional<double> TimelineTimeAt(const ViewerState& state, const Eigen::Vector2d& px);
// The gap strip above the charts (every marker's captured samples, valid or gap, over the
// charts' time axes): the frame's pixel row through the middle of marker k's band.
int GapStripRowPx(const ViewerState& state, size_t marker);
// For choosing samples (alt-drag on the timeline): the time under a pixel column of either
// chart, from the gap strip's top to the chart's bottom, or nothing elsewhere; whether a
// pixel lies in the gap strip; and the markers whose bands the strip's rows y0..y1 (either
// order, clamped to the strip) cross, in marker order.
std::optional<double> TimelineColumnTimeAt(const ViewerState& state, const Eigen::Vector2d& px);
bool InGapStrip(const ViewerState& state, const Eigen::Vector2d& px);
std::vector<size_t> GapStripMarkersBetween(const ViewerState& state, double y0, double y1);
// Above the strip, the warnings (ViewerState::warnings) as small triangles pointing down
// at it: the pixel column of a warning's frame over a chart's time axis, and a pixel row
// that every mark covers (1 px below the marks' top edge, where each is 7 px wide).
int WarningColumnPx(const ViewerState& state, const plot::Chart& chart, const Warning& warning);
int WarningMarksRowPx(const ViewerState& state);

}  // namespace mocap::view
