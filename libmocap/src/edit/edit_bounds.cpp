#include "mocap/edit/edit_bounds.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <string>

#include "internal/number_text.h"
#include "mocap/take/limits.h"

namespace mocap {
namespace {

constexpr double kGrainFraction = 0x1p-30;  // of the clock reading
constexpr double kGrainsPerRange = 8.0;     // a range, and time_s from either end of it

std::string Num(double v) { return internal::NumberText(v); }

// A lower bound for a message: the shortest text, at three digits, that is at least `v`
// (so that the value printed is itself allowed).
std::string AtLeast(double v) {
  if (!(v > 0) || !std::isfinite(v)) return Num(v);
  const double step = std::pow(10.0, std::floor(std::log10(v)) - 2.0);
  double n = std::ceil(v / step);
  while (std::strtod(Num(n * step).c_str(), nullptr) < v) n += 1.0;  // strtod: no throw
  return Num(n * step);
}

// A range exactly (shortest round-trip text): a narrow one must not print as [1.5, 1.5].
std::string Span(const TimeRange& r) {
  std::string text = "[";
  internal::AppendShortest(&text, r.start_s);
  text += ", ";
  internal::AppendShortest(&text, r.end_s);
  return text + "] s";
}

Status Refuse(const std::string& field, const std::string& what) {
  return Status(ErrorCode::kInvalidArgument, "field '" + field + "': " + what);
}

bool UsesTime(EditOp op) {
  return op == EditOp::kTemporalTranslate || op == EditOp::kSpatialTranslate ||
         op == EditOp::kReach || op == EditOp::kVelocity || op == EditOp::kRotate;
}

// The factor by which the op scales the range's time (1 for the others), and its field.
double TimeFactor(const Edit& e, std::string* field) {
  if (e.op == EditOp::kTimeScale) {
    const bool by_duration = std::isfinite(e.duration_s);
    *field = by_duration ? "duration_s" : "factor";
    return by_duration ? e.duration_s / e.range.Width() : e.factor;
  }
  if (e.op == EditOp::kTimeArcLengthScale) {
    *field = "factor";
    return e.factor;
  }
  return 1.0;
}

bool IsScale(EditOp op) {
  return op == EditOp::kTimeScale || op == EditOp::kArcLengthScale ||
         op == EditOp::kTimeArcLengthScale;
}

// The clock readings the edit's knots sit at: its range and the take.
double Magnitude(const Edit& e, const std::optional<EditTake>& take) {
  double m = std::max(std::abs(e.range.start_s), std::abs(e.range.end_s));
  if (take) {
    m = std::max({m, std::abs(take->span.start_s), std::abs(take->span.end_s),
                  take->span.end_s - take->span.start_s});
  }
  return m;
}

Status CheckRange(const Edit& e, double grain, double magnitude) {
  const double least = kGrainsPerRange * grain;
  if (!(e.range.Width() >= least)) {
    return Refuse("range_s", Span(e.range) + " is " + Num(e.range.Width()) +
                                 " s wide, narrower than the edit engine resolves near " +
                                 Num(magnitude) + " s; allowed: at least " + AtLeast(least) +
                                 " s wide");
  }
  return Status::Ok();
}

Status CheckTime(const Edit& e, double grain) {
  const double least = kGrainsPerRange * grain;
  const double from_start = e.time_s - e.range.start_s, to_end = e.range.end_s - e.time_s;
  if (!(from_start >= least) || !(to_end >= least)) {
    return Refuse("time_s", Num(e.time_s) + " is " + Num(std::min(from_start, to_end)) +
                                " s from an end of range_s " + Span(e.range) +
                                "; allowed: at least " + AtLeast(least) + " s inside it");
  }
  if (e.op != EditOp::kVelocity && e.options.shape.k > 0 &&
      !(0.5 * e.options.shape.k * e.range.Width() >= grain)) {
    return Refuse("shape.k", Num(e.options.shape.k) + " makes a plateau of " +
                                 Num(0.5 * e.options.shape.k * e.range.Width()) + " s in range_s " +
                                 Span(e.range) + "; allowed: 0, or at least " +
                                 AtLeast(2.0 * grain / e.range.Width()));
  }
  return Status::Ok();
}

// The largest factor that keeps the clock after the range resolved as finely as `need` s
// (2^-30 of the new end at most `need`), for a message.
double MostFactor(const Edit& e, double need, const std::optional<EditTake>& take) {
  // The new end is base + factor * width, base the range's start or the take's end less
  // the range.
  double base = std::abs(e.range.start_s);
  if (take) base = std::max(base, std::abs(take->span.end_s - e.range.Width()));
  return (need / EditTimeGrain(1.0) - base) / e.range.Width();
}

// The scaled range: finite, wide enough for the end correction's knots, and the motion after
// it moved no further than where the clock still resolves the range (and the take's frames).
Status CheckScale(const Edit& e, double magnitude, const std::optional<EditTake>& take) {
  std::string field;
  const double factor = TimeFactor(e, &field);
  const double value = field == "duration_s" ? e.duration_s : factor;
  const double k = e.options.correction_k;
  const double part = std::min(k / 4.0, k < 0.5 ? 1.0 - 2.0 * k : 1.0);
  const double width = factor * e.range.Width();
  if (!std::isfinite(width) || !std::isfinite(e.range.start_s + width)) {
    return Refuse(
        field, Num(value) + " makes range_s " + Span(e.range) + " last longer than a double holds");
  }
  const double shift = width - e.range.Width();
  double after = std::max(magnitude, std::abs(e.range.start_s + width));
  if (take) after = std::max(after, std::abs(take->span.end_s + shift));
  const double grain = EditTimeGrain(after);
  // What the clock must resolve after the edit: the range, and the take's frames.
  double need = e.range.Width() / kGrainsPerRange;
  if (take && take->rate_hz > 0) need = std::min(need, 1.0 / take->rate_hz);
  if (!field.empty() && !(grain <= need)) {
    return Refuse(field, Num(value) + " would move the motion after range_s " + Span(e.range) +
                             " to " + Num(e.range.start_s + width) +
                             " s, where the edit engine resolves only " + Num(grain) +
                             " s, too coarse for the range" +
                             (take && take->rate_hz > 0 ? " and the frames" : "") +
                             "; allowed: at most " + Num(MostFactor(e, need, take)) +
                             (field == "duration_s" ? " times the range's width" : ""));
  }
  if (!(part * width >= grain)) {
    const double least = grain / part;
    if (field.empty()) {  // arc_length_scale: the correction over the range itself
      return Refuse("correction_k", Num(k) + " leaves the end correction " + Num(part * width) +
                                        " s in range_s " + Span(e.range) +
                                        ", finer than the edit engine resolves near " + Num(after) +
                                        " s; widen the range");
    }
    const std::string allowed = field == "duration_s" ? AtLeast(least) + " s"
                                                      : AtLeast(least / e.range.Width()) +
                                                            " (range_s " + Span(e.range) + ")";
    return Refuse(field, Num(value) + " would make range_s " + Span(e.range) + " last " +
                             Num(width) + " s, too short for the edit engine near " + Num(after) +
                             " s (the end correction, correction_k " + Num(k) +
                             ", needs a grain of " + Num(grain) + " s); allowed: at least " +
                             allowed);
  }
  return Status::Ok();
}

// The take after a time scale: no longer than a take may be.
Status CheckNewLength(const Edit& e, const EditTake& take) {
  std::string field;
  const double factor = TimeFactor(e, &field);
  if (field.empty() || !(take.rate_hz > 0)) return Status::Ok();
  const double value = field == "duration_s" ? e.duration_s : factor;
  const double end = take.span.end_s + (factor - 1.0) * e.range.Width();
  const double frames = std::floor((end - take.span.start_s) * take.rate_hz) + 1.0;
  return CheckTakeSize(frames, take.markers,
                       "field '" + field + "': " + Num(value) + " would make the take run to " +
                           Num(end) + " s at " + Num(take.rate_hz) + " Hz");
}

}  // namespace

double EditTimeGrain(double magnitude_s) {
  return kGrainFraction * std::max(std::abs(magnitude_s), 1.0 / kMaxFrameRateHz);
}

Status CheckEditBounds(const Edit& e, const std::optional<EditTake>& take) {
  if (e.op == EditOp::kRemoveSamples) return Status::Ok();  // frames, checked by the parser
  if (!std::isfinite(e.range.start_s) || !std::isfinite(e.range.end_s) ||
      !std::isfinite(e.range.Width()) || !(e.range.end_s > e.range.start_s)) {
    return Refuse("range_s", Span(e.range) +
                                 "; allowed: [start, end] with start < end, finite and with a "
                                 "finite width");
  }
  std::string field;
  const double factor = TimeFactor(e, &field);
  if (!field.empty() && !(factor > 0 && std::isfinite(factor)))
    return Refuse(field, Num(field == "duration_s" ? e.duration_s : factor) +
                             "; allowed: a positive finite number");
  if (e.op == EditOp::kArcLengthScale && !(e.factor > 0 && std::isfinite(e.factor)))
    return Refuse("factor", Num(e.factor) + "; allowed: a positive finite number");
  const double magnitude = Magnitude(e, take);
  const double grain = EditTimeGrain(magnitude);
  if (Status s = CheckRange(e, grain, magnitude); !s.ok()) return s;
  if (UsesTime(e.op) && std::isfinite(e.time_s)) {
    if (Status s = CheckTime(e, grain); !s.ok()) return s;
  }
  if (IsScale(e.op)) {
    if (Status s = CheckScale(e, magnitude, take); !s.ok()) return s;
  }
  if (take) return CheckNewLength(e, *take);
  return Status::Ok();
}

}  // namespace mocap
