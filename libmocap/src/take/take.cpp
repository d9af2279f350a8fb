#include "mocap/take/take.h"

#include <algorithm>
#include <cmath>

#include "internal/number_text.h"
#include "mocap/take/limits.h"

namespace mocap {

const char* PointKindName(PointKind kind) {
  switch (kind) {
    case PointKind::kMarker:
      return "marker";
    case PointKind::kAngle:
      return "angle";
    case PointKind::kForce:
      return "force";
    case PointKind::kMoment:
      return "moment";
    case PointKind::kPower:
      return "power";
    case PointKind::kScalar:
      return "scalar";
    case PointKind::kReaction:
      return "reaction";
    case PointKind::kOther:
      return "other";
  }
  return "other";
}

std::optional<PointKind> ParsePointKind(std::string_view name) {
  for (PointKind k :
       {PointKind::kMarker, PointKind::kAngle, PointKind::kForce, PointKind::kMoment,
        PointKind::kPower, PointKind::kScalar, PointKind::kReaction, PointKind::kOther}) {
    if (name == PointKindName(k)) return k;
  }
  return std::nullopt;
}

int64_t Track::ValidCount() const {
  int64_t n = 0;
  for (int64_t i = 0; i < FrameCount(); ++i) n += IsValid(i) ? 1 : 0;
  return n;
}

std::vector<FrameRange> ValidRanges(const Track& track) {
  std::vector<FrameRange> ranges;
  const int64_t n = track.FrameCount();
  for (int64_t i = 0; i < n;) {
    if (!track.IsValid(i)) {
      ++i;
      continue;
    }
    FrameRange r{i, i};
    while (r.last + 1 < n && track.IsValid(r.last + 1)) ++r.last;
    ranges.push_back(r);
    i = r.last + 1;
  }
  return ranges;
}

std::vector<FrameRange> GapRanges(const Track& track) {
  std::vector<FrameRange> gaps;
  int64_t next = 0;
  for (const FrameRange& r : ValidRanges(track)) {
    if (r.first > next) gaps.push_back({next, r.first - 1});
    next = r.last + 1;
  }
  if (next < track.FrameCount()) gaps.push_back({next, track.FrameCount() - 1});
  return gaps;
}

GapSummary SummarizeGaps(const Track& track) {
  GapSummary s;
  for (const FrameRange& g : GapRanges(track)) {
    ++s.gaps;
    s.missing_frames += g.size();
    s.longest_gap_frames = std::max(s.longest_gap_frames, g.size());
  }
  return s;
}

const Track* Take::FindTrack(const std::string& name) const {
  for (const Track& t : tracks) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

std::string Take::Property(const std::string& key) const {
  for (const auto& [k, v] : properties) {
    if (k == key) return v;
  }
  return {};
}

Take CopyWithoutBvh(const Take& take) {
  Take out;
  out.frame_rate_hz = take.frame_rate_hz;
  out.first_frame = take.first_frame;
  out.frame_number_base = take.frame_number_base;
  out.source_format = take.source_format;
  out.tracks = take.tracks;
  out.properties = take.properties;
  out.c3d = take.c3d;
  return out;
}

Status CheckCoordinates(const Take& take) {
  for (const Track& t : take.tracks) {
    for (Eigen::Index i = 0; i < t.positions_mm.rows(); ++i) {
      for (int c = 0; c < 3; ++c) {
        const double v = t.positions_mm(i, c);
        if (std::isfinite(v) && std::abs(v) > kMaxCoordinateMm) {
          const std::string bound = internal::NumberText(kMaxCoordinateMm);
          return Status(
              ErrorCode::kInvalidArgument,
              std::string(PointKindName(t.kind)) + " '" + t.name + "', frame " +
                  std::to_string(take.first_frame + take.frame_number_base + i) +
                  (t.IsMarker() ? ": coordinate " + internal::NumberText(v) + " mm is beyond +-" +
                                      bound + " mm, larger than any capture volume"
                                : ": value " + internal::NumberText(v) + " is beyond +-" + bound));
        }
      }
    }
  }
  return Status::Ok();
}

Status Take::Validate() const {
  if (Status s = CheckFrameRate(frame_rate_hz, "the frame rate"); !s.ok()) return s;
  if (Status s = CheckFirstFrame(first_frame, "the first frame"); !s.ok()) return s;
  for (const Track& t : tracks) {
    if (t.FrameCount() != FrameCount()) {
      return {ErrorCode::kInconsistent, "track '" + t.name + "' has " +
                                            std::to_string(t.FrameCount()) + " frames, the take " +
                                            std::to_string(FrameCount())};
    }
    if (t.residuals.size() != 0 && t.residuals.size() != t.FrameCount()) {
      return {ErrorCode::kInconsistent, "track '" + t.name + "' has " +
                                            std::to_string(t.residuals.size()) + " residuals for " +
                                            std::to_string(t.FrameCount()) + " frames"};
    }
    if (!(t.capture_sigma_mm >= 0.0 && t.capture_sigma_mm <= kMaxCaptureSigmaMm)) {
      return {ErrorCode::kInvalidArgument,
              "track '" + t.name + "' records a capture noise sigma of " +
                  internal::NumberText(t.capture_sigma_mm) + " mm; expected 0 to " +
                  internal::NumberText(kMaxCaptureSigmaMm) + " mm"};
    }
  }
  return CheckCoordinates(*this);
}

}  // namespace mocap
