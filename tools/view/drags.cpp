#include "drags.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mocap/edit/graph_edit.h"
#include "mocap/edit/manipulation.h"
#include "mocap/edit/path_edit.h"

namespace mocap::view {
namespace {

// What every drag starts from: the edit's common fields and the dragged piece, copied.
struct DragStart {
  Edit edit;
  Motion piece;
  Camera camera;
};

Result<DragStart> StartAt(const ViewerState& state, size_t marker, EditOp op) {
  const MarkerMotions& m = state.Shown()[marker];
  const Motion* piece = PieceAt(m, state.time_s);
  if (piece == nullptr)
    return Status(ErrorCode::kInvalidArgument,
                  fmt::format("marker '{}' has no fitted motion at {} s", m.name, state.time_s));
  Result<TimeRange> range = EditRangeFor(state, *piece);
  if (!range.ok())
    return Status(range.status().code(), "marker '" + m.name + "': " + range.status().message());
  Edit e;
  e.op = op;
  e.markers.push_back(m.name);
  for (size_t k : state.selection) {
    if (k != marker) e.markers.push_back(state.Shown()[k].name);
  }
  e.time_s = state.time_s;
  e.range = *range;
  e.keep = state.keep;
  e.options.continuity = state.continuity;
  return DragStart{std::move(e), *piece, state.SceneCamera()};
}

// The edit's options with clamping on or off.
EditOptions Clamping(EditOptions o, bool clamp) {
  o.clamp = clamp;
  return o;
}

// One update of a timing drag: the value as asked, or, when the math refuses it, at the
// nearest allowed value (true; `note` says what was refused). The error when even that fails.
Result<bool> UpdateOrClamp(DragSession* session, DragSession* clamped, double value,
                           std::string* note) {
  note->clear();
  Result<Motion> r = session->Update(value);
  if (r.ok()) return false;
  if (Result<Motion> c = clamped->Update(value); c.ok()) {
    *note = "clamped at the allowed limit: " + r.status().message();
    return true;
  }
  return r.status();
}

DragSession::Apply TemporalApply(const Edit& e, bool clamp) {
  return
      [t = e.time_s, range = e.range, options = Clamping(e.options, clamp)](
          const Motion& m, double delta) { return TemporalTranslate(m, t, delta, range, options); };
}

class TemporalDrag : public LiveDrag {
 public:
  explicit TemporalDrag(DragStart start)
      : start_(std::move(start)),
        session_(start_.piece, TemporalApply(start_.edit, false)),
        clamped_(start_.piece, TemporalApply(start_.edit, true)) {}

  Result<Edit> Update(const Eigen::Vector2d& mouse_px) override {
    const double delta =
        TemporalDragDelta(start_.piece, start_.edit.time_s, start_.camera, mouse_px);
    Result<bool> clamp = UpdateOrClamp(&session_, &clamped_, delta, &note_);
    if (!clamp.ok()) return clamp.status();
    Edit e = start_.edit;
    e.delta_mm = delta;
    e.options.clamp = *clamp;
    return e;
  }
  std::string ValueText(const Edit& e) const override {
    return fmt::format("{:+.1f} mm along the path", e.delta_mm);
  }
  Tool tool() const override { return Tool::kTemporal; }

 private:
  DragStart start_;
  DragSession session_, clamped_;
};

class SpatialDrag : public LiveDrag {
 public:
  SpatialDrag(DragStart start, const Eigen::Vector2d& press_px)
      : start_(std::move(start)),
        q_(start_.piece.Position(start_.edit.time_s)),
        press_on_plane_(FilmPlaneDrag(start_.camera, q_, press_px)) {}

  // Prepared on the piece this object holds, once it has its final address.
  Status Prepare() {
    Result<SpatialTranslation> p = SpatialTranslation::Prepare(
        start_.piece, start_.edit.time_s, start_.edit.range, start_.edit.keep, start_.edit.options);
    if (!p.ok()) return p.status();
    prepared_ = std::move(p).value();
    return Status::Ok();
  }
  Result<Edit> Update(const Eigen::Vector2d& mouse_px) override {
    const Eigen::Vector3d delta = FilmPlaneDrag(start_.camera, q_, mouse_px) - press_on_plane_;
    if (Result<Motion> r = prepared_.Apply(delta); !r.ok()) return r.status();
    Edit e = start_.edit;
    e.vector_mm = delta;
    return e;
  }
  std::string ValueText(const Edit& e) const override {
    return fmt::format("[{:.1f}, {:.1f}, {:.1f}] mm ({:.1f} mm)", e.vector_mm.x(), e.vector_mm.y(),
                       e.vector_mm.z(), e.vector_mm.norm());
  }
  Tool tool() const override { return Tool::kSpatial; }

 private:
  DragStart start_;
  Eigen::Vector3d q_;               // the object at the current time, at mouse down
  Eigen::Vector3d press_on_plane_;  // the press's ray on the film-parallel plane through q_
  SpatialTranslation prepared_;
};

DragSession::Apply VelocityApply(const Edit& e, bool clamp) {
  return [t = e.time_s, range = e.range, options = Clamping(e.options, clamp)](
             const Motion& m, double dv) { return ChangeVelocity(m, t, dv, range, options); };
}

DragSession::Apply ScaleApply(const Edit& e, bool distance, bool clamp) {
  return [distance, range = e.range, options = Clamping(e.options, clamp)](const Motion& m,
                                                                           double factor) {
    return distance ? ArcLengthScale(m, range, factor, options)
                    : TimeScale(m, range, factor, options);
  };
}

class VelocityDrag : public LiveDrag {
 public:
  VelocityDrag(DragStart start, double tick_s, double unit_shift_mm)
      : start_(std::move(start)),
        tick_s_(tick_s),
        unit_shift_mm_(unit_shift_mm),
        session_(start_.piece, VelocityApply(start_.edit, false)),
        clamped_(start_.piece, VelocityApply(start_.edit, true)) {}

  Result<Edit> Update(const Eigen::Vector2d& mouse_px) override {
    const double ds = TemporalDragDelta(start_.piece, tick_s_, start_.camera, mouse_px);
    const double dv = ds / unit_shift_mm_;
    Result<bool> clamp = UpdateOrClamp(&session_, &clamped_, dv, &note_);
    if (!clamp.ok()) return clamp.status();
    Edit e = start_.edit;
    e.delta_mm_per_s = dv;
    e.options.clamp = *clamp;
    return e;
  }
  std::string ValueText(const Edit& e) const override {
    return fmt::format("{:+.1f} mm/s at {:.3f} s", e.delta_mm_per_s, e.time_s);
  }
  Tool tool() const override { return Tool::kVelocity; }

 private:
  DragStart start_;
  double tick_s_;         // the dragged tick's time
  double unit_shift_mm_;  // how far the tick moves along the path per mm/s at the edited time
  DragSession session_, clamped_;
};

class ScaleDrag : public LiveDrag {
 public:
  ScaleDrag(DragStart start, bool distance, const plot::Chart& chart, const Eigen::Vector2d& press)
      : start_(std::move(start)),
        distance_(distance),
        chart_(chart),
        press_px_(press),
        s0_(start_.piece.graph().Distance(start_.edit.range.start_s)),
        s1_(start_.piece.graph().Distance(start_.edit.range.end_s)),
        session_(start_.piece, ScaleApply(start_.edit, distance, false)),
        clamped_(start_.piece, ScaleApply(start_.edit, distance, true)) {}

  Result<Edit> Update(const Eigen::Vector2d& mouse_px) override {
    // The end moves with the mouse from where it was grabbed, in the chart's units.
    const cv::Rect& a = chart_.area;
    const Eigen::Vector2d d = mouse_px - press_px_;
    const double factor =
        distance_ ? 1.0 - d.y() / a.height * (chart_.y1 - chart_.y0) / (s1_ - s0_)
                  : 1.0 + d.x() / a.width * (chart_.x1 - chart_.x0) / start_.edit.range.Width();
    if (!(factor > 0.0))
      return Status(ErrorCode::kInvalidArgument,
                    fmt::format("a scale factor must be positive (got {:.3f})", factor));
    Result<bool> clamp = UpdateOrClamp(&session_, &clamped_, factor, &note_);
    if (!clamp.ok()) return clamp.status();
    Edit e = start_.edit;
    e.factor = factor;
    e.options.clamp = *clamp;
    return e;
  }
  std::string ValueText(const Edit& e) const override {
    return fmt::format("x{:.3f} ({})", e.factor, distance_ ? "distance" : "duration");
  }
  Tool tool() const override { return distance_ ? Tool::kArcLengthScale : Tool::kTimeScale; }

 private:
  DragStart start_;
  bool distance_;
  plot::Chart chart_;
  Eigen::Vector2d press_px_;
  double s0_, s1_;  // S at the range's start and end
  DragSession session_, clamped_;
};

// g(t1): how far a change of speed of 1 mm/s at the edited time moves the tick at t1.
Result<double> UnitTickShift(const DragStart& start, double tick_s) {
  const Edit& e = start.edit;
  Result<Motion> unit = ChangeVelocity(start.piece, e.time_s, 1.0, e.range, e.options);
  if (!unit.ok()) return unit.status();
  const double g = unit->graph().Distance(tick_s) - start.piece.graph().Distance(tick_s);
  if (!(std::abs(g) > 1e-9))
    return Status(ErrorCode::kInvalidArgument,
                  fmt::format("the tick at {} s lies outside the edit range [{}, {}] s: a change "
                              "of speed does not move it",
                              tick_s, e.range.start_s, e.range.end_s));
  return g;
}

}  // namespace

Result<TimeRange> EditRangeFor(const ViewerState& state, const Motion& piece) {
  const double t = state.time_s;
  if (const std::optional<TimeRange>& r = state.custom_range; r && r->start_s < t && t < r->end_s &&
                                                              r->start_s >= piece.StartTime() &&
                                                              r->end_s <= piece.EndTime()) {
    return *r;
  }
  return RangeAround(piece, t, state.options.range_half_width_s);
}

std::optional<TimeRange> ShownRange(const ViewerState& state) {
  if (state.drag_range) return state.drag_range;
  if (state.selection.empty()) return std::nullopt;
  const Motion* piece = PieceAt(state.Shown()[state.selection.front()], state.time_s);
  if (piece == nullptr) return std::nullopt;
  Result<TimeRange> r = EditRangeFor(state, *piece);
  if (!r.ok()) return std::nullopt;
  return *r;
}

Result<TimeRange> DraggedRange(const ViewerState& state, bool end,
                               const Eigen::Vector2d& mouse_px) {
  if (state.selection.empty())
    return Status(ErrorCode::kInvalidArgument, "no marker selected: no range to drag");
  const MarkerMotions& m = state.Shown()[state.selection.front()];
  const Motion* piece = PieceAt(m, state.time_s);
  if (piece == nullptr)
    return Status(ErrorCode::kInvalidArgument,
                  fmt::format("marker '{}' has no fitted motion at {} s", m.name, state.time_s));
  Result<TimeRange> range = EditRangeFor(state, *piece);
  if (!range.ok()) return range.status();
  const double frame = 1.0 / state.document.rate_hz();
  const double at = PlaceRangeBar(*piece, state.SceneCamera(), mouse_px).time_s;
  TimeRange r = *range;
  if (end)
    r.end_s = std::clamp(at, std::min(piece->EndTime(), state.time_s + frame), piece->EndTime());
  else
    r.start_s =
        std::clamp(at, piece->StartTime(), std::max(piece->StartTime(), state.time_s - frame));
  return r;
}

Result<TimeRange> RangeAround(const Motion& piece, double t, double half_width_s) {
  const TimeRange r{std::max(piece.StartTime(), t - half_width_s),
                    std::min(piece.EndTime(), t + half_width_s)};
  if (!(r.start_s < t && t < r.end_s)) {
    return Status(ErrorCode::kInvalidArgument,
                  fmt::format("{} s is at an end of its motion [{}, {}] s: an edit needs time on "
                              "both sides (step a frame in)",
                              t, piece.StartTime(), piece.EndTime()));
  }
  return r;
}

Result<std::unique_ptr<LiveDrag>> StartTemporalDrag(const ViewerState& state, size_t marker) {
  Result<DragStart> start = StartAt(state, marker, EditOp::kTemporalTranslate);
  if (!start.ok()) return start.status();
  return std::unique_ptr<LiveDrag>(new TemporalDrag(std::move(start).value()));
}

Result<std::unique_ptr<LiveDrag>> StartSpatialDrag(const ViewerState& state, size_t marker,
                                                   const Eigen::Vector2d& press_px) {
  Result<DragStart> start = StartAt(state, marker, EditOp::kSpatialTranslate);
  if (!start.ok()) return start.status();
  auto drag = std::make_unique<SpatialDrag>(std::move(start).value(), press_px);
  if (Status s = drag->Prepare(); !s.ok()) return s;
  return std::unique_ptr<LiveDrag>(std::move(drag));
}

Result<std::unique_ptr<LiveDrag>> StartVelocityDrag(const ViewerState& state, size_t marker) {
  Result<DragStart> start = StartAt(state, marker, EditOp::kVelocity);
  if (!start.ok()) return start.status();
  const double tick = state.NextTickTime(marker);
  if (!(tick < start->piece.EndTime()))
    return Status(ErrorCode::kInvalidArgument, "no tick after the current time on this piece");
  Result<double> unit = UnitTickShift(*start, tick);
  if (!unit.ok()) return unit.status();
  return std::unique_ptr<LiveDrag>(new VelocityDrag(std::move(start).value(), tick, *unit));
}

Result<std::unique_ptr<LiveDrag>> StartScaleDrag(const ViewerState& state, size_t marker,
                                                 bool distance, const plot::Chart& chart,
                                                 const Eigen::Vector2d& press_px) {
  Result<DragStart> start =
      StartAt(state, marker, distance ? EditOp::kArcLengthScale : EditOp::kTimeScale);
  if (!start.ok()) return start.status();
  start->edit.time_s = std::numeric_limits<double>::quiet_NaN();  // the scales take none
  const TimeRange& r = start->edit.range;
  if (distance &&
      !(start->piece.graph().Distance(r.end_s) > start->piece.graph().Distance(r.start_s)))
    return Status(ErrorCode::kInvalidArgument,
                  "the object does not move over the range: no distance to scale");
  return std::unique_ptr<LiveDrag>(
      new ScaleDrag(std::move(start).value(), distance, chart, press_px));
}

}  // namespace mocap::view
