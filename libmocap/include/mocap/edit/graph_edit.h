// The paper's timing tools (sections 4.1, 4.3 and 4.4) on a motion: each changes S only,
// so the path is kept, and each is applied exactly on S's Bézier form (the displacement
// function mapped to the edited range, S refined at its knots and the control points added:
// the paper's section 7, second method). A tool that would make the object run backwards,
// or past either end of its path, is refused with the interval its parameter may take
// (or, with `clamp`, applied at the nearest end of that interval).
#pragma once

#include "mocap/edit/displacement.h"
#include "mocap/motion/motion.h"
#include "mocap/motion/resample.h"
#include "mocap/motion/time_range.h"
#include "mocap/status.h"

namespace mocap {

// The edited range (motion/time_range.h) lies inside the motion's time span.

struct EditOptions {
  DisplacementShape shape;                  // of the positional displacement function
  Continuity continuity = Continuity::kC1;  // at the ends of the range
  // Range of influence of the scale tools' end corrections: this fraction of the range at
  // each end (in (0, 0.5]).
  double correction_k = 0.25;
  // Apply an out-of-range parameter at the nearest allowed value instead of failing.
  bool clamp = false;

  // Ok, or kInvalidArgument naming the first option out of its range: the shape's k, b1
  // and b2 in [0, 1], a named continuity, correction_k in (0, 0.5]. Every edit checks it
  // (after its range and time), with the edit's name in front of the message.
  Status Validate() const;
};

// 4.1: the object at time t moves by delta_mm along its path (S(t) + delta); S changes
// only inside the range, blended by the positional displacement function.
Result<Motion> TemporalTranslate(const Motion& motion, double t, double delta_mm, TimeRange range,
                                 const EditOptions& options = {});

// 4.4: the speed at time t changes by delta_mm_per_s; the position at t, the path and the
// duration are kept.
Result<Motion> ChangeVelocity(const Motion& motion, double t, double delta_mm_per_s,
                              TimeRange range, const EditOptions& options = {});

// 4.3.3: the range lasts `factor` times as long (path and distance unchanged); later
// motion moves by the change of duration. The new range is [start, start + factor width].
Result<Motion> TimeScale(const Motion& motion, TimeRange range, double factor,
                         const EditOptions& options = {});

// 4.3.2: the distance travelled over the range is scaled by `factor`, its duration kept;
// later motion continues from there (S shifted by the change of distance).
Result<Motion> ArcLengthScale(const Motion& motion, TimeRange range, double factor,
                              const EditOptions& options = {});

// 4.3.1: distance and duration of the range both scaled by `factor`, so the speed is kept;
// later motion moves on in both.
Result<Motion> TimeArcLengthScale(const Motion& motion, TimeRange range, double factor,
                                  const EditOptions& options = {});

// The same tools on S alone, for any path S measures distance along: `length` is the
// path's length L (S must stay within [0, L]) and its unit, which names the parameters in
// messages ("delta_mm", "delta_deg_per_s"). The Motion functions above are these with
// {path().Length(), "mm"} and the path kept; a rotation motion (skeleton/rotation_motion.h)
// uses them with its angle in degrees. Same checks, same refusals, same results bit for bit.
struct PathLength {
  double value = 0.0;       // L, in `unit`s
  const char* unit = "mm";  // "mm" for a marker's path, "deg" for a rotation's
};

Result<MotionGraph> TemporalTranslateGraph(const MotionGraph& graph, PathLength length, double t,
                                           double delta, TimeRange range,
                                           const EditOptions& options = {});
Result<MotionGraph> ChangeVelocityGraph(const MotionGraph& graph, PathLength length, double t,
                                        double delta_per_s, TimeRange range,
                                        const EditOptions& options = {});
Result<MotionGraph> TimeScaleGraph(const MotionGraph& graph, PathLength length, TimeRange range,
                                   double factor, const EditOptions& options = {});
Result<MotionGraph> ArcLengthScaleGraph(const MotionGraph& graph, PathLength length,
                                        TimeRange range, double factor,
                                        const EditOptions& options = {});
Result<MotionGraph> TimeArcLengthScaleGraph(const MotionGraph& graph, PathLength length,
                                            TimeRange range, double factor,
                                            const EditOptions& options = {});

// The paper's first method (section 7): S sampled at the frames inside the range, the
// displacement `scale * f((t - start) / width)` added sample by sample, and a monotone
// cubic through the samples (frames outside the range keep S's samples). Fails when the
// displaced samples decrease.
Result<MotionGraph> DisplaceSampled(const MotionGraph& graph, const PiecewiseBezier1& f,
                                    double scale, TimeRange range, const FrameTimes& frames);

}  // namespace mocap
