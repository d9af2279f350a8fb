#include "mocap/edit/edit_list.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "internal/number_text.h"
#include "mocap/edit/edit_bounds.h"
#include "mocap/edit/time_warp.h"

namespace mocap {

const char* EditOpName(EditOp op) {
  switch (op) {
    case EditOp::kTemporalTranslate:
      return "temporal_translate";
    case EditOp::kSpatialTranslate:
      return "spatial_translate";
    case EditOp::kReach:
      return "reach";
    case EditOp::kTimeScale:
      return "time_scale";
    case EditOp::kArcLengthScale:
      return "arc_length_scale";
    case EditOp::kTimeArcLengthScale:
      return "time_arc_length_scale";
    case EditOp::kVelocity:
      return "velocity";
    case EditOp::kRemoveSamples:
      return "remove_samples";
    case EditOp::kRotate:
      return "rotate";
  }
  return "?";
}

namespace {

constexpr EditOp kEditOps[] = {
    EditOp::kTemporalTranslate, EditOp::kSpatialTranslate, EditOp::kReach,
    EditOp::kTimeScale,         EditOp::kArcLengthScale,   EditOp::kTimeArcLengthScale,
    EditOp::kVelocity,          EditOp::kRemoveSamples,    EditOp::kRotate};

}  // namespace

std::optional<EditOp> EditOpFromName(std::string_view name) {
  for (EditOp op : kEditOps) {
    if (name == EditOpName(op)) return op;
  }
  return std::nullopt;
}

std::string EditOpNames() {
  std::string names;
  for (EditOp op : kEditOps) names += (names.empty() ? "" : ", ") + std::string(EditOpName(op));
  return names;
}

namespace {

bool Covers(const Motion& m, const TimeRange& r) {
  return m.StartTime() <= r.start_s && m.EndTime() >= r.end_s;
}

double ScaleFactor(const Edit& e) {
  return std::isfinite(e.duration_s) ? e.duration_s / e.range.Width() : e.factor;
}

// The edit on one motion (the first marker's, or each marker's own).
Result<Motion> EditOne(const Edit& e, const Motion& m, const Eigen::Vector3d& move) {
  switch (e.op) {
    case EditOp::kTemporalTranslate:
      return TemporalTranslate(m, e.time_s, e.delta_mm, e.range, e.options);
    case EditOp::kVelocity:
      return ChangeVelocity(m, e.time_s, e.delta_mm_per_s, e.range, e.options);
    case EditOp::kTimeScale:
      return TimeScale(m, e.range, ScaleFactor(e), e.options);
    case EditOp::kArcLengthScale:
      return ArcLengthScale(m, e.range, e.factor, e.options);
    case EditOp::kTimeArcLengthScale:
      return TimeArcLengthScale(m, e.range, e.factor, e.options);
    case EditOp::kSpatialTranslate:
      return SpatialTranslate(m, e.time_s, move, e.range, e.keep, e.options);
    case EditOp::kReach: {
      ReachOptions o;
      o.edit = e.options;
      return Reach(m, e.time_s, e.vector_mm, e.range, e.keep, o);
    }
    case EditOp::kRemoveSamples:
    case EditOp::kRotate:
      break;
  }
  return Status(ErrorCode::kInvalidArgument, "unknown edit");
}

// Why a named marker cannot take an edit over `range`: the range lies outside its motion,
// runs past one of its ends, or holds a gap that splits it into pieces.
std::string NoMotionOverRange(const MarkerMotions& m, const TimeRange& range) {
  const std::string span =
      "[" + internal::NumberText(range.start_s) + ", " + internal::NumberText(range.end_s) + "] s";
  if (m.pieces.empty())
    return "marker '" + m.name + "' has no fitted motion at all (too few valid samples)";
  const double start = m.pieces.front().StartTime(), end = m.pieces.back().EndTime();
  const std::string motion = "its motion runs from " + internal::NumberText(start) + " s to " +
                             internal::NumberText(end) + " s";
  if (range.end_s <= start || range.start_s >= end)
    return "range_s " + span + " lies outside marker '" + m.name + "': " + motion;
  if (range.start_s < start || range.end_s > end)
    return "range_s " + span + " runs past the ends of marker '" + m.name + "': " + motion;
  std::string pieces;
  for (const Motion& p : m.pieces) {
    pieces += (pieces.empty() ? "" : ", ") + std::string("[") +
              internal::NumberText(p.StartTime()) + ", " + internal::NumberText(p.EndTime()) + "]";
  }
  return "range_s " + span + " holds a gap of marker '" + m.name +
         "' longer than the bridged gaps; its motion is in pieces " + pieces +
         " s: choose a range inside one piece";
}

bool IsTiming(EditOp op) {
  return op == EditOp::kTemporalTranslate || op == EditOp::kVelocity || op == EditOp::kTimeScale;
}

std::string Span(const TimeRange& r) {
  return "[" + internal::NumberText(r.start_s) + ", " + internal::NumberText(r.end_s) + "] s";
}

// A marker and the index of its piece whose time span holds the range.
struct Covering {
  MarkerMotions* marker = nullptr;
  size_t piece = 0;
};

// The new timing of a timing edit: the reference's piece with the edit itself, the warp of
// the take's clock and the change of duration.
struct Timing {
  std::optional<Motion> edited_reference;
  std::optional<TimeWarp> warp;
  std::optional<WarpMemo> memo;  // of `warp`, shared by the pieces it warps
  double shift = 0.0;
};

// The edit on the reference's piece; the warp waits until a piece needs it.
Status EditReference(const Edit& e, const Covering& reference, Timing* t) {
  const Motion& original = reference.marker->pieces[reference.piece];
  if (!std::isfinite(e.time_s) && e.op != EditOp::kTimeScale)
    return Status(ErrorCode::kInvalidArgument, "time_s is missing");
  Result<Motion> r = EditOne(e, original, e.vector_mm);
  if (!r.ok())
    return Status(r.status().code(),
                  "marker '" + reference.marker->name + "': " + r.status().message());
  t->shift = r->EndTime() - original.EndTime();
  t->edited_reference = std::move(r).value();
  return Status::Ok();
}

// Builds the warp from the reference's edit when a piece overlapping the range needs it (a
// single motion's edit needs none, so an edit on one marker works as the tool alone does).
Status WarpFromReference(const Edit& e, const Covering& reference, Timing* t) {
  const Motion& original = reference.marker->pieces[reference.piece];
  TimeRange new_range = e.range;
  new_range.end_s += t->shift;
  Result<TimeWarp> w =
      TimeWarp::FromEdit(original.graph(), t->edited_reference->graph(), new_range);
  if (!w.ok())
    return Status(w.status().code(),
                  "marker '" + reference.marker->name + "': " + w.status().message());
  t->warp = std::move(w).value();
  return Status::Ok();
}

// No named marker spans the range. Only a time scale's warp is known without one; the
// others are defined by where a marker is along its path.
Status WarpWithoutReference(const Edit& e, const std::string& what,
                            const std::vector<MarkerMotions*>& targets, Timing* t) {
  std::string why;
  if (targets.size() == 1) why = " (" + NoMotionOverRange(*targets[0], e.range) + ")";
  if (e.op != EditOp::kTimeScale) {
    return Status(
        ErrorCode::kInvalidArgument,
        what + ": no named marker has a fitted motion over the whole range, and " +
            EditOpName(e.op) + " takes the timing of the take from one that has" + why +
            "; choose a range that one of them spans without a gap, or name such a marker");
  }
  double start = std::numeric_limits<double>::infinity(), end = -start;
  for (const MarkerMotions* m : targets) {
    for (const Motion& p : m->pieces) {
      start = std::min(start, p.StartTime());
      end = std::max(end, p.EndTime());
    }
  }
  if (!(start <= end)) {
    return Status(ErrorCode::kInvalidArgument,
                  what + ": none of the named markers has a fitted motion" + why);
  }
  if (e.range.start_s < start || e.range.end_s > end) {
    return Status(ErrorCode::kInvalidArgument,
                  what + ": the range must lie within the named markers' motion, which runs from " +
                      internal::NumberText(start) + " s to " + internal::NumberText(end) + " s" +
                      why);
  }
  Result<TimeWarp> w = TimeWarp::FromTimeScale(e.range, ScaleFactor(e), e.options);
  if (!w.ok()) return Status(w.status().code(), what + ": " + w.status().message());
  t->shift = w->shift_s();
  t->warp = std::move(w).value();
  return Status::Ok();
}

// One piece in the new timing: kept before the range, shifted after it, warped over it.
Result<Motion> RetimedPiece(const Edit& e, double rate_hz, const Covering& reference,
                            const Motion& piece, Timing* t) {
  if (piece.EndTime() <= e.range.start_s) return piece;  // before the range
  if (piece.StartTime() >= e.range.end_s) return ShiftedInTime(piece, t->shift);  // after it
  if (!t->warp) {
    if (Status s = WarpFromReference(e, reference, t); !s.ok()) return s;
  }
  if (!t->memo) t->memo.emplace(*t->warp);
  return WarpMotion(piece, *t->warp, rate_hz, &*t->memo);
}

// A timing edit on a set of markers: one warp of the take's clock, applied to every piece of
// every named marker, gaps and all. The warp is the reference's (the first named marker
// with a piece over the whole range), or for a time scale with no such marker the clock's
// own time scale. Nothing is changed unless every piece can be warped.
Status ApplyTiming(const Edit& e, double rate_hz, const std::vector<MarkerMotions*>& targets,
                   const Covering& reference, double* duration_change_s,
                   std::optional<TimeWarp>* clock) {
  const std::string what = std::string(EditOpName(e.op)) + " over range_s " + Span(e.range);
  Timing timing;
  if (Status s = reference.marker != nullptr ? EditReference(e, reference, &timing)
                                             : WarpWithoutReference(e, what, targets, &timing);
      !s.ok()) {
    return s;
  }
  // Every piece of every named marker in the new timing.
  std::vector<std::vector<Motion>> results(targets.size());
  for (size_t k = 0; k < targets.size(); ++k) {
    MarkerMotions* m = targets[k];
    for (size_t p = 0; p < m->pieces.size(); ++p) {
      const Motion& piece = m->pieces[p];
      if (m == reference.marker && p == reference.piece) {
        results[k].push_back(*timing.edited_reference);
        continue;
      }
      Result<Motion> moved = RetimedPiece(e, rate_hz, reference, piece, &timing);
      if (!moved.ok()) {
        return Status(moved.status().code(), what + ": marker '" + m->name + "', its piece [" +
                                                 internal::NumberText(piece.StartTime()) + ", " +
                                                 internal::NumberText(piece.EndTime()) +
                                                 "] s: " + moved.status().message());
      }
      results[k].push_back(std::move(moved).value());
    }
  }
  if (clock != nullptr && !timing.warp) {
    if (Status s = WarpFromReference(e, reference, &timing); !s.ok())
      return Status(s.code(), what + ": the take's clock: " + s.message());
  }
  for (size_t k = 0; k < targets.size(); ++k) targets[k]->pieces = std::move(results[k]);
  if (duration_change_s != nullptr) *duration_change_s = timing.shift;
  if (clock != nullptr) *clock = timing.warp;
  return Status::Ok();
}

// The markers named, in the order named (all of them for none).
Status NamedTargets(const Edit& e, std::vector<MarkerMotions>* markers,
                    std::vector<MarkerMotions*>* targets) {
  if (e.markers.empty()) {
    for (MarkerMotions& m : *markers) targets->push_back(&m);
    return Status::Ok();
  }
  for (const std::string& name : e.markers) {
    auto it = std::find_if(markers->begin(), markers->end(),
                           [&](const MarkerMotions& m) { return m.name == name; });
    if (it == markers->end())
      return Status(ErrorCode::kInvalidArgument, "no marker named '" + name + "'");
    targets->push_back(&*it);
  }
  return Status::Ok();
}

// The reference: the first named marker with a piece over the whole range.
Covering FindReference(const Edit& e, const std::vector<MarkerMotions*>& targets) {
  Covering reference;
  for (MarkerMotions* m : targets) {
    for (size_t p = 0; p < m->pieces.size() && reference.marker == nullptr; ++p) {
      if (Covers(m->pieces[p], e.range)) reference = Covering{m, p};
    }
    if (reference.marker != nullptr) break;
  }
  return reference;
}

// A spatial edit's pieces: on each marker the piece over the range. A marker without one
// fails the edit when named, and is left unedited, with a warning, under "all".
Status PiecesOverRange(const Edit& e, const std::vector<MarkerMotions*>& targets,
                       std::vector<std::string>* warnings, std::vector<Covering>* edited) {
  for (MarkerMotions* m : targets) {
    size_t piece = m->pieces.size();
    for (size_t p = 0; p < m->pieces.size(); ++p) {
      if (Covers(m->pieces[p], e.range)) piece = p;
    }
    if (piece == m->pieces.size()) {
      if (!e.markers.empty())
        return Status(ErrorCode::kInvalidArgument, NoMotionOverRange(*m, e.range));
      warnings->push_back("marker '" + m->name +
                          "' has no fitted motion over range_s; left unedited");
      continue;
    }
    edited->push_back(Covering{m, piece});
  }
  if (edited->empty())
    return Status(ErrorCode::kInvalidArgument, "no marker has a fitted motion over range_s");
  return Status::Ok();
}

// The spatial edit on each piece, the first marker's first; `results` in the order of
// `edited`.
Status EditPieces(const Edit& e, const std::vector<Covering>& edited,
                  std::vector<Motion>* results) {
  // The first marker's edit.
  const Motion& first = edited[0].marker->pieces[edited[0].piece];
  const Eigen::Vector3d move = e.op == EditOp::kReach
                                   ? Eigen::Vector3d(e.vector_mm - first.Position(e.time_s))
                                   : e.vector_mm;
  Result<Motion> reference_edit = EditOne(e, first, move);
  if (!reference_edit.ok()) {
    return Status(reference_edit.status().code(),
                  "marker '" + edited[0].marker->name + "': " + reference_edit.status().message());
  }
  results->push_back(std::move(reference_edit).value());
  for (size_t i = 1; i < edited.size(); ++i) {
    const Motion& m = edited[i].marker->pieces[edited[i].piece];
    // The others take the first marker's move (a reach's target is the first marker's).
    Result<Motion> r = e.op == EditOp::kReach
                           ? SpatialTranslate(m, e.time_s, move, e.range, e.keep, e.options)
                           : EditOne(e, m, move);
    if (!r.ok())
      return Status(r.status().code(),
                    "marker '" + edited[i].marker->name + "': " + r.status().message());
    results->push_back(std::move(r).value());
  }
  return Status::Ok();
}

// Commit: the edited pieces, and later pieces moved by each marker's change of duration.
Status CommitPieces(const std::vector<Covering>& edited, std::vector<Motion>* results) {
  for (size_t i = 0; i < edited.size(); ++i) {
    MarkerMotions* m = edited[i].marker;
    const size_t p = edited[i].piece;
    const double dt = (*results)[i].EndTime() - m->pieces[p].EndTime();
    m->pieces[p] = std::move((*results)[i]);
    for (size_t later = p + 1; later < m->pieces.size() && dt != 0.0; ++later) {
      Motion& piece = m->pieces[later];
      Result<Motion> shifted = ShiftedInTime(piece, dt);
      if (!shifted.ok()) return shifted.status();
      piece = std::move(shifted).value();
    }
  }
  return Status::Ok();
}

// A spatial edit: on each marker the piece over the range.
Status ApplySpatial(const Edit& e, const std::vector<MarkerMotions*>& targets,
                    std::vector<std::string>* warnings, double* duration_change_s) {
  std::vector<Covering> edited;
  if (Status s = PiecesOverRange(e, targets, warnings, &edited); !s.ok()) return s;
  const bool needs_time = e.op != EditOp::kArcLengthScale && e.op != EditOp::kTimeArcLengthScale;
  if (needs_time && !std::isfinite(e.time_s))
    return Status(ErrorCode::kInvalidArgument, "time_s is missing");
  std::vector<Motion> results;
  if (Status s = EditPieces(e, edited, &results); !s.ok()) return s;
  const Motion& first = edited[0].marker->pieces[edited[0].piece];
  if (duration_change_s != nullptr) *duration_change_s = results[0].EndTime() - first.EndTime();
  return CommitPieces(edited, &results);
}

// What the bounds of an edit need of the take: the time span of every marker's motion
// (nothing when none has one), the rate and the number of markers.
std::optional<EditTake> TakeOf(const std::vector<MarkerMotions>& markers, double rate_hz) {
  EditTake take;
  take.span = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const MarkerMotions& m : markers) {
    for (const Motion& p : m.pieces) {
      take.span.start_s = std::min(take.span.start_s, p.StartTime());
      take.span.end_s = std::max(take.span.end_s, p.EndTime());
    }
  }
  if (!(take.span.start_s <= take.span.end_s)) return std::nullopt;
  take.rate_hz = rate_hz > 0 && std::isfinite(rate_hz) ? rate_hz : 0.0;
  take.markers = static_cast<double>(markers.size());
  return take;
}

}  // namespace

Status ApplyEdit(const Edit& e, double rate_hz, std::vector<MarkerMotions>* markers,
                 std::vector<std::string>* warnings, double* duration_change_s,
                 std::optional<TimeWarp>* clock) {
  if (clock != nullptr) clock->reset();
  if (e.op == EditOp::kRemoveSamples) {
    return Status(ErrorCode::kInvalidArgument,
                  "remove_samples refits the markers from the take's frames: apply it with "
                  "ApplyTakeEdit (document/remove_samples.h)");
  }
  if (e.op == EditOp::kRotate) {
    return Status(ErrorCode::kInvalidArgument,
                  "rotate turns a joint of a BVH skeleton, not a marker's motion: `mocap edit "
                  "X.bvh` applies it (edit/skeleton_edit.h); the marker fits here cannot show it");
  }
  if (Status s = CheckEditBounds(e, TakeOf(*markers, rate_hz)); !s.ok()) return s;
  std::vector<MarkerMotions*> targets;
  if (Status s = NamedTargets(e, markers, &targets); !s.ok()) return s;
  const Covering reference = FindReference(e, targets);
  // A reach to a point on the reference's path is a timing edit.
  const bool timing = IsTiming(e.op) || (e.op == EditOp::kReach && reference.marker != nullptr &&
                                         IsOnPath(reference.marker->pieces[reference.piece].path(),
                                                  e.vector_mm, ReachOptions{}.on_path_mm));
  if (timing) return ApplyTiming(e, rate_hz, targets, reference, duration_change_s, clock);
  return ApplySpatial(e, targets, warnings, duration_change_s);
}

}  // namespace mocap
