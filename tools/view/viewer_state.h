// Everything the viewer shows and edits: the document (take, fit, edit list), the camera,
// the current time, the selection, the active tool and its settings, and the status line's
// last message. A drag's live preview is a second set of motions shown instead of the
// document's until the drag is committed or cancelled.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "document.h"
#include "fit_findings.h"
#include "mocap/edit/path_edit.h"
#include "mocap/plot/view.h"
#include "mocap/status.h"
#include "orbit_camera.h"

namespace mocap::view {

enum class Tool {
  kSelect,          // clicks pick markers
  kTemporal,        // dragging the object along its path (temporal translation)
  kSpatial,         // dragging it in the film-parallel plane (spatial translation)
  kOrbit,           // dragging empty space turns the camera
  kPan,             // shift-dragging empty space moves it
  kVelocity,        // dragging the next tick along the path (the speed at the current time)
  kRangeBar,        // dragging the range's green (start) or red (end) bar along the path
  kScrub,           // dragging the playhead on the timeline
  kTimeScale,       // dragging the range's end across the S chart (its duration)
  kArcLengthScale,  // dragging it up or down the S chart (its distance)
  kSampleSpan,      // alt-dragging across the timeline: the frames `x` removes
};
const char* ToolName(Tool tool);

struct ViewerOptions {
  int width_px = 1280;  // the whole frame: scene, status line and timeline panel
  int height_px = 800;
  int tick_frames = 4;              // ticks across the selected paths every this many frames
  int max_ticks = 400;              // per path: the interval is thinned to a multiple, as plot does
  double pick_radius_px = 8.0;      // a click picks the nearest marker within this distance
  double range_half_width_s = 0.5;  // the edit range: the current time +- this, inside the piece
  double drag_threshold_px = 3.0;   // a press that moves less than this is a click

  // An error naming the first field out of its range: width_px in [320, 16384], height_px
  // in [360, 16384], tick_frames and max_ticks at least 1, pick_radius_px in (0, 1000],
  // range_half_width_s in (0, 3600], drag_threshold_px in [0, 1000].
  Status Validate() const;
};

struct ViewerState {
  Document document;
  // What the fit found in the capture (one per marker; empty: nothing is marked), and the
  // warnings they make, in order (SetFindings sets both).
  std::vector<MarkerFindings> findings;
  std::vector<Warning> warnings;
  // The warning the playhead was last sent to (n, p), so that several at one frame are
  // walked one by one.
  std::optional<size_t> current_warning;
  ViewerOptions options;
  OrbitCamera camera;
  plot::ViewKind view_kind = plot::ViewKind::kPerspective;
  double time_s = 0.0;            // the current time, on a frame
  std::vector<size_t> selection;  // marker indices (Document::markers()), in selection order
  Tool tool = Tool::kSelect;
  Keep keep = Keep::kDuration;  // spatial drags: keep the range's duration or its velocity
  Continuity continuity = Continuity::kC1;
  std::optional<std::vector<MarkerMotions>> preview;  // during a drag: the motions shown
  std::optional<TimeRange> drag_range;                // during a drag: its range
  // The edit range as its bars were dragged; used while it holds the current time strictly
  // inside, else the current time +- options.range_half_width_s is.
  std::optional<TimeRange> custom_range;
  // The frames chosen for removal (alt-drag on the timeline; Frame()'s numbering), or
  // nothing: `x` then removes the selection's samples at the current frame.
  std::optional<mocap::FrameRange> sample_span;
  std::string last_value;     // the last edit's value, for the status line ("12.5 mm")
  std::string last_refusal;   // the last edit the math refused, and why
  std::string message;        // the last thing done (saved, undone, ...)
  bool playing = false;       // playback at real speed (space), driven by time passing
  double play_clock_s = 0.0;  // while playing: the unrounded time the playhead has reached

  void SetFindings(std::vector<MarkerFindings> found);
  // The motions shown: the drag's preview, else the document's.
  const std::vector<MarkerMotions>& Shown() const {
    return preview ? *preview : document.markers();
  }
  // The frame of the current time on the take's clock (first_frame + row: 0 at time 0) and
  // the time of such a frame; FileFrame() is the number the file gives it (what the status
  // line, --state-json and an edit list's frames show: Take::frame_number_base added).
  int64_t Frame() const;
  int64_t FileFrame() const { return Frame() + document.take().frame_number_base; }
  double TimeOfFrame(int64_t frame) const;
  // The first and last frame the time may take (the take's, and the edits' later end).
  int64_t FirstFrame() const;
  int64_t LastFrame() const;
  // The scene's height in the frame (the rest is the status line and the timeline).
  int SceneHeightPx() const;
  Camera SceneCamera() const { return camera.ToCamera(options.width_px, SceneHeightPx()); }
  // The marker's shown position at the current time (NaN in a gap).
  Eigen::Vector3d PositionAt(size_t marker) const;
  bool IsSelected(size_t marker) const;
  // The interval between the ticks drawn on a marker's path (s): tick_frames frames, thinned
  // to a multiple so that the path has at most max_ticks (plot::DrawPathView's rule); and
  // the first tick time after the current time, on the ticks' grid from the take's start.
  double TickIntervalS(size_t marker) const;
  double NextTickTime(size_t marker) const;
  // The box around every marker's shown motion (control points), for "fit all", and around
  // the selected markers' (every marker's when none is selected), for "frame the selection".
  void SceneBox(Eigen::Vector3d* lo, Eigen::Vector3d* hi) const;
  void SelectionBox(Eigen::Vector3d* lo, Eigen::Vector3d* hi) const;
};

// The frame's layout: the scene on top, a status line, the timeline panel under it.
struct FrameLayout {
  int scene_height_px = 0;
  int status_height_px = 0;
  int timeline_top_px = 0;
  int timeline_height_px = 0;
};
FrameLayout LayoutOf(const ViewerOptions& options);

// The piece of `marker` whose time span holds t strictly inside, or nullptr.
const Motion* PieceAt(const MarkerMotions& marker, double t);

}  // namespace mocap::view
