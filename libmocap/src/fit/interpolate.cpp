#include "mocap/fit/interpolate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "internal/number_text.h"
#include "mocap/take/limits.h"

namespace mocap {

Result<Motion> InterpolateMotion(const Eigen::MatrixX3d& p, double start_time_s, double rate_hz,
                                 const ArcLengthOptions& arc_length) {
  const Eigen::Index n = p.rows();
  if (n < 2) return Status(ErrorCode::kInvalidArgument, "interpolation needs at least two samples");
  if (!p.allFinite())
    return Status(ErrorCode::kInvalidArgument, "interpolation needs finite samples (no gaps)");
  if (!(rate_hz > 0.0)) return Status(ErrorCode::kInvalidArgument, "frame rate must be positive");
  // Catmull–Rom tangents (per unit u), one-sided at the ends.
  auto tangent = [&](Eigen::Index i) -> Eigen::Vector3d {
    if (i == 0) return (p.row(1) - p.row(0)).transpose();
    if (i == n - 1) return (p.row(n - 1) - p.row(n - 2)).transpose();
    return 0.5 * (p.row(i + 1) - p.row(i - 1)).transpose();
  };
  std::vector<Bezier3> segments(static_cast<size_t>(n - 1));
  Eigen::Vector3d m0 = tangent(0);
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const Eigen::Vector3d m1 = tangent(i + 1);
    const Eigen::Vector3d a = p.row(i).transpose(), b = p.row(i + 1).transpose();
    segments[static_cast<size_t>(i)] = Bezier3{{a, a + m0 / 3.0, b - m1 / 3.0, b}};
    m0 = m1;
  }
  MotionPath path(PiecewiseBezier3(std::move(segments)), arc_length);
  std::vector<double> s(static_cast<size_t>(n));
  s[0] = 0.0;
  for (Eigen::Index i = 1; i < n; ++i) {
    // Knot i starts segment i (the last knot ends the last segment).
    s[static_cast<size_t>(i)] =
        i + 1 < n ? path.arc_length().Length(CurveParameter{static_cast<int>(i), 0.0})
                  : path.Length();
  }
  Result<MotionGraph> graph = MotionGraph::FromFrameSamples(start_time_s, rate_hz, s);
  if (!graph.ok()) return graph.status();
  return Motion::Create(std::move(path), std::move(graph).value());
}

namespace {

Status CheckOutputRate(double rate) { return CheckFrameRate(rate, "the output rate"); }

// The output's first frame (the input's start on the new grid) within kMaxFirstFrame, so
// that every writer can hold it: checked before any work.
Status CheckOutputFirstFrame(const Take& take, double rate) {
  if (take.FrameCount() == 0) return Status::Ok();
  const double first = take.StartTime() * rate;
  if (std::abs(first) <= static_cast<double>(kMaxFirstFrame)) return Status::Ok();
  return Status(ErrorCode::kInvalidArgument,
                "at " + internal::NumberText(rate) + " Hz the output's first frame would be " +
                    internal::NumberText(first) + " (the input starts at " +
                    internal::NumberText(take.StartTime()) + " s), beyond the accepted -" +
                    std::to_string(kMaxFirstFrame) + " to " + std::to_string(kMaxFirstFrame));
}

}  // namespace

Status InterpolateTakeOptions::Validate() const {
  if (rate_hz) {
    if (Status s = CheckOutputRate(*rate_hz); !s.ok()) return s;
  }
  if (Status s = arc_length.Validate(); !s.ok()) return s;
  return resample.Validate();
}

Result<InterpolateTakeResult> InterpolateTake(const Take& take,
                                              const InterpolateTakeOptions& options) {
  const Status valid = take.Validate();
  if (!valid.ok()) return valid;
  if (Status s = options.Validate(); !s.ok()) return s;
  // The take's own rate (kept when none is given) must be one the output can have too; a
  // given rate was checked with the options.
  const double rate = options.rate_hz.value_or(take.frame_rate_hz);
  if (!options.rate_hz) {
    if (Status s = CheckOutputRate(rate); !s.ok()) return s;
  }
  if (Status s = CheckOutputFirstFrame(take, rate); !s.ok()) return s;
  if (take.FrameCount() > 0) {
    const double frames = (take.EndTime() - take.StartTime()) * rate + 1;
    if (Status s = CheckTakeSize(frames, static_cast<double>(take.tracks.size()),
                                 "at " + internal::NumberText(rate) + " Hz the output");
        !s.ok()) {
      return s;
    }
  }
  for (const std::string& name : options.markers) {
    if (take.FindTrack(name) == nullptr)
      return Status(ErrorCode::kInvalidArgument, "no marker named '" + name + "' in the take");
  }

  InterpolateTakeResult result;
  Take& out = result.take;
  out.frame_rate_hz = rate;
  out.properties = take.properties;
  FrameTimes grid{0.0, rate, 0};
  if (take.FrameCount() > 0) grid = FrameTimesWithin(take.StartTime(), take.EndTime(), rate);
  out.first_frame = static_cast<int64_t>(std::llround(grid.first_time_s * rate));

  for (const Track& track : take.tracks) {
    if (!options.markers.empty() && std::find(options.markers.begin(), options.markers.end(),
                                              track.name) == options.markers.end()) {
      continue;
    }
    Track resampled;
    resampled.name = track.name;
    resampled.file_label = track.file_label;
    resampled.positions_mm.setConstant(grid.count, 3, std::numeric_limits<double>::quiet_NaN());
    int runs = 0, segments = 0;
    for (const FrameRange& range : ValidRanges(track)) {
      const double t0 = take.Time(range.first), t1 = take.Time(range.last);
      const FrameTimes frames = FrameTimesWithin(t0, t1, rate);
      if (frames.count == 0) continue;
      const int64_t row = std::llround((frames.first_time_s - grid.first_time_s) * rate);
      ++runs;
      if (range.size() == 1) {  // a lone sample: kept where the grid meets it, never spread
        resampled.positions_mm.row(row) = track.positions_mm.row(range.first);
        continue;
      }
      Result<Motion> motion =
          InterpolateMotion(track.positions_mm.middleRows(range.first, range.size()), t0,
                            take.frame_rate_hz, options.arc_length);
      if (!motion.ok()) {
        return Status(motion.status().code(), "marker '" + track.name + "', frames " +
                                                  std::to_string(take.first_frame + range.first) +
                                                  "-" +
                                                  std::to_string(take.first_frame + range.last) +
                                                  ": " + motion.status().message());
      }
      segments += motion->path().curve().SegmentCount();
      resampled.positions_mm.middleRows(row, frames.count) =
          Resample(*motion, frames, options.resample);
    }
    out.tracks.push_back(std::move(resampled));
    result.runs.push_back(runs);
    result.segments.push_back(segments);
  }
  return result;
}

}  // namespace mocap
