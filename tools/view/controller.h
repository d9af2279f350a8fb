// Events to edits: the one handler that both the window's mouse and key callbacks and a
// script's events call (window.h, events.h). Clicks select, drags on a marker are the
// paper's drags (drags.h) previewed live and committed as one edit on release, drags on
// empty space move the camera, keys change the view, the time, the tool settings and walk
// the edit list (the bindings are in the README's table).
#pragma once

#include <functional>
#include <memory>
#include <optional>

#include "drags.h"
#include "events.h"
#include "viewer_state.h"

namespace mocap::view {

class Controller {
 public:
  // `save`: writes the edit list (--save-edits); called after every committed edit, on `w`
  // and on quit. Empty: nothing is saved.
  using Save = std::function<Status(const ViewerState&)>;
  Controller(ViewerState* state, Save save) : state_(state), save_(std::move(save)) {}

  // Handles one event; true once the viewer is asked to quit (q or Esc; twice when there
  // are edits not saved, since there is no --save-edits or it failed).
  bool Handle(const InputEvent& event);
  bool quit() const { return quit_; }
  // The window was closed: true when the viewer may quit now; false the first time with
  // edits not saved (the window then opens again and the status line asks: closing it
  // again, q or Esc quits without them).
  bool WindowClosed();
  // Ends a drag in progress without committing it (the events ran out, the window closed):
  // the document's motions are shown again.
  void CancelDrag();
  // Saves (when there is a `save`) and says so in the status line; the result of save.
  Status SaveNow();

 private:
  // What a press can grab: a marker's dot, the next tick on a selected marker's path,
  // one of the range's bars on the first selected marker's path, or the range's end on the
  // timeline's S chart.
  enum class Grab { kMarker, kNextTick, kStartBar, kEndBar, kRangeEndOnTimeline };
  struct Target {
    Grab grab = Grab::kMarker;
    size_t marker = 0;
  };
  struct Press {
    Eigen::Vector2d at = Eigen::Vector2d::Zero(), last = Eigen::Vector2d::Zero();
    Modifiers modifiers;
    std::optional<size_t> marker;  // the marker whose dot was pressed on
    std::optional<Target> target;  // what was pressed on
    bool was_selected = false;
    bool dragging = false;
  };
  void OnDown(const InputEvent& e);
  void OnMove(const InputEvent& e);
  void OnUp(const InputEvent& e);
  void OnKey(int key);
  bool CameraKey(int key);  // false: not one of these
  bool TimeKey(int key);
  // n, p: the playhead to the next or previous warning, which the status line names.
  void JumpToWarning(bool next);
  void EditKey(int key);
  void AutoSave();  // after a commit, undo or redo: saves, and says so only when it fails
  void StartDrag(const Eigen::Vector2d& mouse_px);  // the first move past the threshold
  void UpdateDrag(const Eigen::Vector2d& mouse_px);
  // The preview: the document's motions with this edit applied (only the markers the edit
  // names are recomputed); unchanged when the edit is refused.
  Status PreviewEdit(const Edit& edit);
  void CommitDrag();
  void ClickSelect();
  // Samples: the frame nearest a time (within the take), the markers an alt-drag on the
  // gap strip crossed (added to the selection with shift), and `x`: the selected markers'
  // samples over the chosen frames (the current frame when none are chosen) removed as
  // one remove_samples edit.
  int64_t FrameNear(double t) const;
  void ChooseSpanMarkers(const Eigen::Vector2d& end_px);
  void RemoveChosenSamples();
  void StepFrames(int64_t frames);
  void SetTime(double t);  // on the frame at or before t, within the take
  void Play(double ms);    // time passing: the playhead moves on while playing
  void TogglePlay();
  void ChangeView(plot::ViewKind kind);
  void FitAll();
  // The nearest thing within the pick radius; a marker's dot wins a tie.
  std::optional<Target> Pick(const Eigen::Vector2d& px) const;
  void UpdateRangeBar(const Eigen::Vector2d& mouse_px);
  // A press on the timeline: on the range's end in the S chart (a scale drag to come), else
  // the playhead goes there.
  void PressTimeline(double t, Press* p);

  ViewerState* state_;
  Save save_;
  std::optional<Press> press_;
  std::unique_ptr<LiveDrag> drag_;
  std::optional<Edit> last_valid_;  // the drag's last edit the math accepted
  int64_t span_anchor_ = 0;         // an alt-drag's first frame
  bool quit_ = false;
  bool unsaved_ = false;       // edits committed, undone or redone since the last save
  bool confirm_quit_ = false;  // q or Esc was pressed once with unsaved edits
};

// "Fit all": the camera framing every marker's motion; "frame the selection": framing the
// selected markers' motions (all of them when none is selected).
void FitCameraToScene(ViewerState* state);
void FrameSelection(ViewerState* state);
// "Frame the edit range": framing the selected markers' motion over the range on show (the
// selection when there is none).
void FrameRange(ViewerState* state);

}  // namespace mocap::view
