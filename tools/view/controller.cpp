#include "controller.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "renderer.h"

namespace mocap::view {
namespace {

constexpr double kRangeStep = 1.25;  // [ and ] narrow and widen the edit range by this

}  // namespace

void FitCameraToScene(ViewerState* s) {
  Eigen::Vector3d lo, hi;
  s->SceneBox(&lo, &hi);
  s->camera.FitBox(lo, hi, s->options.width_px, s->SceneHeightPx());
}

void FrameSelection(ViewerState* s) {
  Eigen::Vector3d lo, hi;
  s->SelectionBox(&lo, &hi);
  s->camera.FitBox(lo, hi, s->options.width_px, s->SceneHeightPx());
}

void FrameRange(ViewerState* s) {
  const std::optional<TimeRange> r = ShownRange(*s);
  if (!r) return FrameSelection(s);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (size_t k : s->selection) {
    const Motion* piece = PieceAt(s->Shown()[k], s->time_s);
    if (piece == nullptr) continue;
    for (int i = 0; i <= 64; ++i) {
      const double t =
          std::clamp(r->start_s + r->Width() * i / 64.0, piece->StartTime(), piece->EndTime());
      const Eigen::Vector3d p = piece->Position(t);
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    }
  }
  s->camera.FitBox(lo, hi, s->options.width_px, s->SceneHeightPx());
}

bool Controller::Handle(const InputEvent& e) {
  switch (e.kind) {
    case EventKind::kDown:
      OnDown(e);
      break;
    case EventKind::kMove:
      OnMove(e);
      break;
    case EventKind::kUp:
      OnUp(e);
      break;
    case EventKind::kKey:
      OnKey(e.key);
      break;
    case EventKind::kWheel:
      state_->camera.Zoom(e.wheel_notches);
      break;
    case EventKind::kWait:
      Play(e.wait_ms);
      break;
  }
  return quit_;
}

std::optional<Controller::Target> Controller::Pick(const Eigen::Vector2d& px) const {
  const Camera camera = state_->SceneCamera();
  std::optional<Target> best;
  double best_d = state_->options.pick_radius_px;
  const auto consider = [&](const Eigen::Vector3d& p, Target target) {
    if (!p.allFinite() || (p - camera.eye).dot(camera.Forward()) <= 0.0) return;
    const double d = (camera.Project(p) - px).norm();
    if (d < best_d || (d <= best_d && !best)) best_d = d, best = target;
  };
  for (size_t k = 0; k < state_->Shown().size(); ++k)
    consider(state_->PositionAt(k), Target{Grab::kMarker, k});
  for (size_t k : state_->selection) {
    const Motion* piece = PieceAt(state_->Shown()[k], state_->time_s);
    const double tick = state_->NextTickTime(k);
    if (piece != nullptr && tick <= piece->EndTime())
      consider(piece->Position(tick), Target{Grab::kNextTick, k});
  }
  if (const std::optional<TimeRange> r = ShownRange(*state_)) {
    const size_t k = state_->selection.front();
    const Motion* piece = PieceAt(state_->Shown()[k], state_->time_s);
    consider(piece->Position(r->start_s), Target{Grab::kStartBar, k});
    consider(piece->Position(r->end_s), Target{Grab::kEndBar, k});
  }
  return best;
}

void Controller::OnDown(const InputEvent& e) {
  if (drag_) return;  // a second press during a drag is ignored
  Press p;
  p.at = p.last = e.px;
  p.modifiers = e.modifiers;
  if (e.modifiers.alt) {
    if (const std::optional<double> t = TimelineColumnTimeAt(*state_, e.px)) {
      // Choosing samples: the frames under the drag, and on the gap strip its markers.
      p.dragging = true;
      state_->tool = Tool::kSampleSpan;
      state_->playing = false;
      span_anchor_ = FrameNear(*t);
      state_->sample_span = mocap::FrameRange{span_anchor_, span_anchor_};
      press_ = p;
      return;
    }
  }
  if (const std::optional<double> t = TimelineTimeAt(*state_, e.px)) {
    PressTimeline(*t, &p);
    press_ = p;
    return;
  }
  if (e.px.y() < state_->SceneHeightPx()) p.target = Pick(e.px);
  if (p.target && p.target->grab == Grab::kMarker) p.marker = p.target->marker;
  if (p.marker) {
    p.was_selected = state_->IsSelected(*p.marker);
    if (!p.was_selected) {
      if (!e.modifiers.shift) state_->selection.clear();
      state_->selection.push_back(*p.marker);
    }
  }
  press_ = p;
}

void Controller::PressTimeline(double t, Press* p) {
  constexpr double kGrabPx = 6.0;
  plot::Chart distance, speed;
  PlaceTimelineCharts(*state_, &distance, &speed);
  const std::optional<TimeRange> r = ShownRange(*state_);
  const cv::Rect& a = distance.area;
  if (r && p->at.x() >= a.x && p->at.x() < a.x + a.width &&
      std::abs(distance.ToPixel(r->end_s, 0).x - p->at.x()) <= kGrabPx) {
    p->target = Target{Grab::kRangeEndOnTimeline, state_->selection.front()};
    return;  // which scale waits for the drag's direction
  }
  // Elsewhere the playhead jumps there and follows the drag, and the frames chosen for
  // removal are let go.
  state_->sample_span.reset();
  p->dragging = true;
  state_->tool = Tool::kScrub;
  state_->playing = false;
  SetTime(t);
}

void Controller::OnMove(const InputEvent& e) {
  if (!press_) return;
  Press& p = *press_;
  if (!p.dragging && (e.px - p.at).norm() >= state_->options.drag_threshold_px) {
    p.dragging = true;
    StartDrag(e.px);
  }
  if (!p.dragging) return;
  const Eigen::Vector2d d = e.px - p.last;
  p.last = e.px;
  switch (state_->tool) {
    case Tool::kOrbit:
      state_->camera.Orbit(d.x(), d.y());
      break;
    case Tool::kPan:
      state_->camera.Pan(d.x(), d.y(), state_->options.width_px, state_->SceneHeightPx());
      break;
    case Tool::kTemporal:
    case Tool::kSpatial:
    case Tool::kVelocity:
    case Tool::kTimeScale:
    case Tool::kArcLengthScale:
      UpdateDrag(e.px);
      break;
    case Tool::kRangeBar:
      UpdateRangeBar(e.px);
      break;
    case Tool::kScrub:
      if (const std::optional<double> t = TimelineTimeAt(*state_, e.px)) SetTime(*t);
      break;
    case Tool::kSampleSpan: {
      // The time under the mouse on the chart the drag began on, clamped to its ends (the
      // mouse may leave it, or pass over the other chart).
      plot::Chart distance, speed;
      PlaceTimelineCharts(*state_, &distance, &speed);
      const plot::Chart& c = p.at.x() >= speed.area.x ? speed : distance;
      const double u = std::clamp((e.px.x() - c.area.x) / c.area.width, 0.0, 1.0);
      const int64_t f = FrameNear(c.x0 + u * (c.x1 - c.x0));
      state_->sample_span = mocap::FrameRange{std::min(f, span_anchor_), std::max(f, span_anchor_)};
      break;
    }
    case Tool::kSelect:
      break;
  }
}

int64_t Controller::FrameNear(double t) const {
  const int64_t f = static_cast<int64_t>(std::llround(t * state_->document.rate_hz()));
  return std::clamp(f, state_->FirstFrame(), state_->LastFrame());
}

void Controller::ChooseSpanMarkers(const Eigen::Vector2d& end_px) {
  if (!InGapStrip(*state_, press_->at)) return;  // on a chart: the selection stays
  std::vector<size_t> markers = GapStripMarkersBetween(*state_, press_->at.y(), end_px.y());
  if (press_->modifiers.shift) {
    for (size_t k : state_->selection) {
      if (std::find(markers.begin(), markers.end(), k) == markers.end()) markers.push_back(k);
    }
  }
  state_->selection = std::move(markers);
}

void Controller::RemoveChosenSamples() {
  if (state_->selection.empty()) {
    state_->last_refusal = "x removes the selected markers' samples: select a marker first";
    return;
  }
  const int64_t base = state_->document.take().frame_number_base;
  const mocap::FrameRange span =
      state_->sample_span.value_or(mocap::FrameRange{state_->Frame(), state_->Frame()});
  // Nothing to take out (every selected marker in a gap there): refused, no edit.
  const double t0 = state_->TimeOfFrame(span.first) - 1e-9,
               t1 = state_->TimeOfFrame(span.last) + 1e-9;
  bool any = false;
  for (size_t k : state_->selection) {
    for (const Motion& p : state_->document.markers()[k].pieces)
      any = any || (p.StartTime() <= t1 && p.EndTime() >= t0);
  }
  if (!any) {
    state_->last_refusal = fmt::format(
        "x: the selected markers have no samples in frames {}-{} (a gap): nothing to remove",
        span.first + base, span.last + base);
    return;
  }
  Edit e;
  e.op = EditOp::kRemoveSamples;
  for (size_t k : state_->selection) e.markers.push_back(state_->document.markers()[k].name);
  e.frame_first = span.first + base;
  e.frame_last = span.last + base;
  std::vector<std::string> warnings;
  if (Status s = state_->document.Commit(e, &warnings); !s.ok()) {
    state_->last_refusal = "not removed: " + s.message();
    return;
  }
  state_->last_refusal.clear();
  state_->sample_span.reset();
  state_->last_value = e.frame_first == e.frame_last
                           ? fmt::format("frame {}", e.frame_first)
                           : fmt::format("frames {}-{}", e.frame_first, e.frame_last);
  state_->message = fmt::format("committed edit {} (remove_samples, {} marker{}){}",
                                state_->document.applied_count(), e.markers.size(),
                                e.markers.size() == 1 ? "" : "s",
                                warnings.empty() ? "" : ": " + warnings.front());
  AutoSave();
}

void Controller::OnUp(const InputEvent& e) {
  if (!press_) return;
  if (press_->dragging) {
    if ((e.px - press_->last).norm() > 0.0) OnMove(e);
    if (state_->tool == Tool::kSampleSpan) ChooseSpanMarkers(e.px);
    if (drag_) CommitDrag();
  } else {
    ClickSelect();
  }
  state_->tool = Tool::kSelect;
  press_.reset();
}

void Controller::ClickSelect() {
  const Press& p = *press_;
  std::vector<size_t>& sel = state_->selection;
  if (!p.marker) {
    if (!p.target && !p.modifiers.shift) sel.clear();  // a click on empty space
    return;
  }
  if (!p.was_selected) return;  // selected on the press
  if (p.modifiers.shift)
    sel.erase(std::remove(sel.begin(), sel.end(), *p.marker), sel.end());
  else
    sel = {*p.marker};
}

void Controller::StartDrag(const Eigen::Vector2d& mouse_px) {
  const Press& p = *press_;
  if (!p.target) {
    state_->tool = p.modifiers.shift ? Tool::kPan : Tool::kOrbit;
    return;
  }
  const size_t k = p.target->marker;
  Result<std::unique_ptr<LiveDrag>> drag =
      Status(ErrorCode::kInvalidArgument, "nothing to drag there");
  switch (p.target->grab) {
    case Grab::kStartBar:
    case Grab::kEndBar:
      state_->tool = Tool::kRangeBar;
      return;
    case Grab::kNextTick:
      drag = StartVelocityDrag(*state_, k);
      break;
    case Grab::kRangeEndOnTimeline: {
      plot::Chart distance, speed;
      PlaceTimelineCharts(*state_, &distance, &speed);
      const Eigen::Vector2d d = mouse_px - p.at;
      drag = StartScaleDrag(*state_, k, std::abs(d.y()) > std::abs(d.x()), distance, p.at);
      break;
    }
    case Grab::kMarker:
      drag = p.modifiers.ctrl ? StartSpatialDrag(*state_, k, p.at) : StartTemporalDrag(*state_, k);
      break;
  }
  if (!drag.ok()) {
    state_->tool = Tool::kSelect;
    state_->last_refusal = drag.status().message();
    return;
  }
  drag_ = std::move(drag).value();
  state_->tool = drag_->tool();
  state_->last_refusal.clear();
  last_valid_.reset();
}

void Controller::UpdateRangeBar(const Eigen::Vector2d& mouse_px) {
  Result<TimeRange> r = DraggedRange(*state_, press_->target->grab == Grab::kEndBar, mouse_px);
  if (!r.ok()) {
    state_->last_refusal = r.status().message();
    return;
  }
  state_->custom_range = *r;
  state_->last_value = fmt::format("range [{:.3f}, {:.3f}] s", r->start_s, r->end_s);
}

Status Controller::PreviewEdit(const Edit& edit) {
  const std::vector<MarkerMotions>& start = state_->document.markers();
  if (!state_->preview) state_->preview = start;  // the drag's first update: one full copy
  std::vector<MarkerMotions>& preview = *state_->preview;
  // The named markers back at the start state (the others never differ from it), and
  // what they show now, kept in case the edit is refused.
  std::vector<std::pair<size_t, MarkerMotions>> shown;
  for (size_t k = 0; k < start.size(); ++k) {
    if (std::find(edit.markers.begin(), edit.markers.end(), start[k].name) == edit.markers.end())
      continue;
    shown.emplace_back(k, std::move(preview[k]));
    preview[k] = start[k];
  }
  std::vector<std::string> warnings;
  Status s = ApplyEdit(edit, state_->document.rate_hz(), &preview, &warnings);
  if (!s.ok()) {
    for (auto& [k, m] : shown) preview[k] = std::move(m);
  }
  return s;
}

void Controller::UpdateDrag(const Eigen::Vector2d& mouse_px) {
  if (!drag_) return;
  Result<Edit> edit = drag_->Update(mouse_px);
  Status s = edit.ok() ? PreviewEdit(*edit) : edit.status();
  if (!s.ok()) {
    // Refused: the last valid state stays on screen, and the status line says why.
    state_->last_refusal = "refused, kept the last valid state: " + s.message();
    return;
  }
  state_->last_refusal = drag_->note();  // a clamp at the allowed limit, or nothing
  state_->drag_range = edit->range;
  state_->last_value = drag_->ValueText(*edit) + (drag_->note().empty() ? "" : " (clamped)");
  last_valid_ = *edit;
}

void Controller::CommitDrag() {
  if (last_valid_) {
    std::vector<std::string> warnings;
    if (Status s = state_->document.Commit(*last_valid_, &warnings); !s.ok()) {
      state_->last_refusal = "not committed: " + s.message();
    } else {
      state_->message = fmt::format("committed edit {} ({})", state_->document.applied_count(),
                                    EditOpName(last_valid_->op));
      AutoSave();
    }
  }
  drag_.reset();
  last_valid_.reset();
  state_->preview.reset();
  state_->drag_range.reset();
}

void Controller::CancelDrag() {
  drag_.reset();
  last_valid_.reset();
  press_.reset();
  state_->preview.reset();
  state_->drag_range.reset();
  state_->tool = Tool::kSelect;
}

bool Controller::WindowClosed() {
  CancelDrag();
  if (unsaved_ && !confirm_quit_) {
    confirm_quit_ = true;
    state_->message =
        "the window was closed with unsaved edits (no --save-edits): close it again, or q or "
        "Esc, to quit without them";
    return false;
  }
  quit_ = true;
  return true;
}

Status Controller::SaveNow() {
  if (!save_) {
    state_->message = "no --save-edits file: nothing saved";
    return Status::Ok();
  }
  Status s = save_(*state_);
  state_->message = s.ok() ? fmt::format("saved {} edits", state_->document.applied_count())
                           : "not saved: " + s.message();
  if (s.ok()) unsaved_ = false;
  return s;
}

void Controller::StepFrames(int64_t frames) {
  state_->playing = false;
  SetTime(state_->TimeOfFrame(state_->Frame() + frames));
}

void Controller::SetTime(double t) {
  const int64_t frame = static_cast<int64_t>(std::floor(t * state_->document.rate_hz() + 1e-6));
  state_->time_s =
      state_->TimeOfFrame(std::clamp(frame, state_->FirstFrame(), state_->LastFrame()));
}

void Controller::Play(double ms) {
  if (!state_->playing) return;
  state_->play_clock_s += 1e-3 * ms;
  SetTime(state_->play_clock_s);
  if (state_->Frame() >= state_->LastFrame()) state_->playing = false;  // the end: stop there
}

void Controller::TogglePlay() {
  state_->playing = !state_->playing;
  if (!state_->playing) return;
  if (state_->Frame() >= state_->LastFrame()) SetTime(state_->TimeOfFrame(state_->FirstFrame()));
  state_->play_clock_s = state_->time_s;
}

void Controller::ChangeView(plot::ViewKind kind) {
  state_->view_kind = kind;
  state_->camera.SetView(kind);
}

void Controller::FitAll() { FitCameraToScene(state_); }

void Controller::OnKey(int key) {
  if (drag_) return;  // keys wait until the drag is released
  if (key == 'q' || key == kKeyEscape) {
    if (unsaved_ && !confirm_quit_) {
      confirm_quit_ = true;
      state_->message = "unsaved edits (no --save-edits): q or Esc again quits without them";
      return;
    }
    quit_ = true;
    return;
  }
  confirm_quit_ = false;
  if (key == ' ') {
    TogglePlay();
    return;
  }
  if (!CameraKey(key) && !TimeKey(key)) EditKey(key);
}

bool Controller::CameraKey(int key) {
  ViewerState& s = *state_;
  switch (key) {
    case '1':
      ChangeView(plot::ViewKind::kFront);
      return true;
    case '2':
      ChangeView(plot::ViewKind::kSide);
      return true;
    case '3':
      ChangeView(plot::ViewKind::kTop);
      return true;
    case '4':
      ChangeView(plot::ViewKind::kPerspective);
      return true;
    case 'a':
      FitAll();
      return true;
    case 'f':
      FrameSelection(state_);
      return true;
    case 'r':
      FrameRange(state_);
      return true;
    case '+':
    case '=':
      s.camera.Zoom(1.0);
      return true;
    case '-':
      s.camera.Zoom(-1.0);
      return true;
    case 'A':
      s.selection.clear();
      for (size_t k = 0; k < s.Shown().size(); ++k) s.selection.push_back(k);
      return true;
  }
  return false;
}

bool Controller::TimeKey(int key) {
  switch (key) {
    case '.':
    case kKeyRight:
      StepFrames(1);
      return true;
    case ',':
    case kKeyLeft:
      StepFrames(-1);
      return true;
    case '>':
      StepFrames(10);
      return true;
    case '<':
      StepFrames(-10);
      return true;
    case kKeyHome:
      StepFrames(std::numeric_limits<int32_t>::min());
      return true;
    case kKeyEnd:
      StepFrames(std::numeric_limits<int32_t>::max());
      return true;
    case 'n':
      JumpToWarning(true);
      return true;
    case 'p':
      JumpToWarning(false);
      return true;
  }
  return false;
}

void Controller::JumpToWarning(bool next) {
  ViewerState& s = *state_;
  const std::vector<Warning>& w = s.warnings;
  const int64_t frame = s.Frame();
  // From the warning last jumped to while the playhead is still on its frame (the next of
  // several there), else from the playhead's frame.
  const bool on_current =
      s.current_warning && *s.current_warning < w.size() && w[*s.current_warning].frame == frame;
  std::optional<size_t> to;
  if (next) {
    size_t i = on_current ? *s.current_warning + 1 : 0;
    while (i < w.size() && !on_current && w[i].frame <= frame) ++i;
    if (i < w.size()) to = i;
  } else {
    std::ptrdiff_t i = on_current ? static_cast<std::ptrdiff_t>(*s.current_warning) - 1
                                  : static_cast<std::ptrdiff_t>(w.size()) - 1;
    while (i >= 0 && !on_current && w[static_cast<size_t>(i)].frame >= frame) --i;
    if (i >= 0) to = static_cast<size_t>(i);
  }
  if (!to) {
    s.message = w.empty() ? "the fit has no warnings"
                          : fmt::format("no warning {} frame {}", next ? "after" : "before", frame);
    return;
  }
  s.playing = false;
  s.current_warning = to;
  SetTime(s.TimeOfFrame(w[*to].frame));
  s.message = fmt::format(
      "warning {}/{}: {}", *to + 1, w.size(),
      WarningText(w[*to], s.Shown()[w[*to].marker].name, s.document.take().frame_number_base));
}

void Controller::EditKey(int key) {
  ViewerState& s = *state_;
  switch (key) {
    case 'k':
      s.keep = s.keep == Keep::kDuration ? Keep::kVelocity : Keep::kDuration;
      break;
    case 'c':
      s.continuity = s.continuity == Continuity::kC1 ? Continuity::kC2 : Continuity::kC1;
      break;
    case '[':
      s.custom_range.reset();
      s.options.range_half_width_s =
          std::max(1.0 / s.document.rate_hz(), s.options.range_half_width_s / kRangeStep);
      break;
    case ']':
      s.custom_range.reset();
      s.options.range_half_width_s = std::min(3600.0, s.options.range_half_width_s * kRangeStep);
      break;
    case 'z':
      s.message = s.document.Undo() ? fmt::format("undone: {} edits", s.document.applied_count())
                                    : "nothing to undo";
      AutoSave();
      break;
    case 'y':
    case 'Z':
      s.message = s.document.Redo() ? fmt::format("redone: {} edits", s.document.applied_count())
                                    : "nothing to redo";
      AutoSave();
      break;
    case 'w':
      SaveNow();
      break;
    case 'x':
    case kKeyDelete:
      RemoveChosenSamples();
      break;
  }
}

void Controller::AutoSave() {
  unsaved_ = true;
  if (!save_) return;
  if (Status s = save_(*state_); !s.ok()) {
    state_->message = "not saved: " + s.message();
    return;
  }
  unsaved_ = false;
}

}  // namespace mocap::view
