// The paper's drags on the object (section 5), live: each starts from the motions as they
// are at mouse down, turns every mouse position into the edit it means (recomputed from the
// start, never accumulated), and is committed on release as one entry of the edit list.
// - temporal translation: the object moves along its path to the point of Q closest to the
//   ray through the mouse (TemporalDragDelta), through a DragSession on its piece;
// - spatial translation: the object moves with the mouse in the plane through it parallel
//   to the film plane (the move between the rays through the press and the mouse, at the
//   object's depth), through a SpatialTranslation prepared once at mouse down;
// - velocity: the next tick after the current time (at t1) is dragged along the path, to
//   the point of Q closest to the mouse ray, ds further along it; the speed at the current
//   time t changes by dv, through a DragSession on ChangeVelocity (position at t, path and
//   duration kept). The paper's dv = ds / (t1 - t) (VelocityDragDelta) is the first-order
//   form; since ChangeVelocity moves S(t1) by dv g(t1), linear in dv, the drag measures
//   g(t1) once (a unit change) and takes dv = ds / g(t1), so the tick lands under the mouse;
// - time scale and arc-length scale: the range's end (t_beta, S(t_beta)) dragged on the
//   timeline's S chart, horizontally (the range lasts factor times as long: the end moves
//   in time with the mouse) or vertically (the distance over the range is scaled: S at the
//   end moves with the mouse), through a DragSession on TimeScale or ArcLengthScale.
// A temporal, velocity or scale edit the math refuses clamps at the allowed limit: the edit
// is returned with options.clamp set (the math then applies the nearest allowed value, by
// bisection, so the list replays it exactly) and note() says so. Any other refusal is
// returned as the error; the caller keeps the last valid edit.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "mocap/edit/edit_list.h"
#include "mocap/plot/chart.h"
#include "mocap/status.h"
#include "viewer_state.h"

namespace mocap::view {

class LiveDrag {
 public:
  virtual ~LiveDrag() = default;
  // The edit for this mouse position, or why the math refuses it.
  virtual Result<Edit> Update(const Eigen::Vector2d& mouse_px) = 0;
  // The edit's value for the status line ("12.5 mm", "[0, 0, 30] mm").
  virtual std::string ValueText(const Edit& edit) const = 0;
  virtual Tool tool() const = 0;
  // After an Update the timing math refused (running backwards, past the path's end) and
  // that was applied at the nearest allowed value instead (the edit carries
  // options.clamp): what was refused, with the allowed interval. Empty otherwise.
  const std::string& note() const { return note_; }

 protected:
  std::string note_;
};

// The edit range of a drag at time t on a piece: t +- half_width_s, inside the piece; an
// error when t is at an end of the piece (no room on one side).
Result<TimeRange> RangeAround(const Motion& piece, double t, double half_width_s);
// The range a drag at the current time on `piece` takes: the state's custom range (its
// dragged bars) when it holds the current time strictly inside and lies in the piece, else
// RangeAround with the options' half-width.
Result<TimeRange> EditRangeFor(const ViewerState& state, const Motion& piece);
// The edit range on show: the drag's, else the one a drag of the first selected marker
// would take at the current time; empty when there is none.
std::optional<TimeRange> ShownRange(const ViewerState& state);

// A drag on `marker` (an index of state.Shown()) at the current time, pressed at `press_px`,
// the other selected markers moving with it (the edit names the dragged one first). Errors
// say why no drag can start there (a gap at the current time, an end of the motion).
Result<std::unique_ptr<LiveDrag>> StartTemporalDrag(const ViewerState& state, size_t marker);
Result<std::unique_ptr<LiveDrag>> StartSpatialDrag(const ViewerState& state, size_t marker,
                                                   const Eigen::Vector2d& press_px);
Result<std::unique_ptr<LiveDrag>> StartVelocityDrag(const ViewerState& state, size_t marker);
// `chart`: the S chart as drawn (its pixels to times and distances); `distance`: vertical;
// `press_px`: where the end was grabbed (it then moves with the mouse from there).
Result<std::unique_ptr<LiveDrag>> StartScaleDrag(const ViewerState& state, size_t marker,
                                                 bool distance, const plot::Chart& chart,
                                                 const Eigen::Vector2d& press_px);

// A range bar dragged along the first selected marker's path: the bar goes to the time the
// object passes the point of Q closest to the mouse ray (PlaceRangeBar), kept inside the
// piece and on its side of the current time (at least a frame away). `end`: the red bar.
// The new range, or why there is none.
Result<TimeRange> DraggedRange(const ViewerState& state, bool end, const Eigen::Vector2d& mouse_px);

}  // namespace mocap::view
