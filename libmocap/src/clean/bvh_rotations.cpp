#include "mocap/clean/bvh_rotations.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>

#include "internal/number_text.h"
#include "mocap/fit/fit_rotation.h"
#include "mocap/fit/noise.h"
#include "mocap/skeleton/euler.h"
#include "mocap/skeleton/skeleton.h"

namespace mocap {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
// A rewritten triple lies a whole turn or the other Euler solution away from the input: at
// least 180 degrees on some channel. Anything under this is the rounding of the recovery.
constexpr double kOtherRepresentationDeg = 90.0;
// Within this of a whole-turn offset (degrees), the rewritten triple is the input's turned.
constexpr double kSameAnglesDeg = 1e-6;

Status Invalid(const std::string& what) {
  return Status(ErrorCode::kInvalidArgument, "BVH rotation cleanup options: " + what);
}

// The rotation angle of a* b (degrees), accurate near 0 (an atan2, not an acos).
double AngleBetweenDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond d = a.normalized().conjugate() * b.normalized();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w())) * kRadToDeg;
}

// How an output triple relates to the input's: the same angles turned by whole turns, or
// the other Euler solution (θ1 + 180, 180 - θ2, θ3 + 180) turned by whole turns.
struct Relation {
  bool flip = false;
  Eigen::Vector3d turns = Eigen::Vector3d::Zero();
  bool operator==(const Relation& o) const { return flip == o.flip && turns == o.turns; }
  bool operator!=(const Relation& o) const { return !(*this == o); }
};

// The largest |v_c| over the first `channels` components.
double MaxAbs(const Eigen::Vector3d& v, int channels) {
  double m = 0.0;
  for (int c = 0; c < channels; ++c) m = std::max(m, std::abs(v[c]));
  return m;
}

Relation Relate(const Eigen::Vector3d& out, const Eigen::Vector3d& in, int channels) {
  Relation r;
  double off = 0.0;
  for (int c = 0; c < channels; ++c) {
    const double d = out[c] - in[c];
    r.turns[c] = std::round(d / 360.0);
    off = std::max(off, std::abs(d - 360.0 * r.turns[c]));
  }
  if (channels < 3 || off <= kSameAnglesDeg) return r;
  r.flip = true;
  const Eigen::Vector3d other(in[0] + 180.0, 180.0 - in[1], in[2] + 180.0);
  r.turns = ((out - other) / 360.0).array().round().matrix();
  return r;
}

// The number of decimals a token was written with; -1 for none or an exponent form.
int Decimals(const std::string& token) {
  if (token.find_first_of("eE") != std::string::npos) return -1;
  const size_t dot = token.find('.');
  if (dot == std::string::npos) return -1;
  return static_cast<int>(token.size() - dot - 1);
}

// `value` written as the file wrote the token it replaces (as many decimals), or in the
// shortest text that reads back exactly where that token had none.
std::string AngleText(double value, const std::string& replaced) {
  const int decimals = Decimals(replaced);
  std::string text;
  if (decimals >= 1 && decimals <= 17 && std::abs(value) < 1e9) {
    char buffer[64];
    const auto r =
        std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed, decimals);
    text.assign(buffer, r.ptr);
  } else {
    internal::AppendShortest(&text, value);
  }
  return text;
}

// One joint's cleanup: its track as quaternions, spikes, the optional fit, then its rows
// written in order, each near the previous output row.
class JointCleaner {
 public:
  JointCleaner(const SkeletonJoint& joint, const BvhRotationCleanOptions& options,
               double frame_time_s, BvhRecord* out)
      : joint_(joint),
        options_(options),
        frame_time_s_(frame_time_s),
        out_(*out),
        n_(out->motion.rows()),
        channels_(static_cast<int>(joint.rotation_columns.size())) {}

  Result<JointRotationReport> Run();

 private:
  Eigen::Vector3d InputAngles(Eigen::Index f) const {
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    for (int c = 0; c < channels_; ++c)
      a[c] = out_.motion(f, joint_.rotation_columns[static_cast<size_t>(c)]);
    return a;
  }
  Status FindSpikes();
  Status FitForSmoothing();
  void WriteRows();
  // The angles of `q` nearest `near` on the joint's channels (the missing ones 0).
  Eigen::Vector3d Nearest(const Eigen::Quaterniond& q, const Eigen::Vector3d& near) const {
    Eigen::Vector3d u = EulerFromQuaternion(joint_.order, q, near);
    for (int c = channels_; c < 3; ++c) u[c] = 0.0;
    return u;
  }
  // Writes `angles` into row f where they differ from the input; returns the angles as the
  // written text reads back.
  Eigen::Vector3d Write(Eigen::Index f, const Eigen::Vector3d& angles);

  const SkeletonJoint& joint_;
  const BvhRotationCleanOptions& options_;
  const double frame_time_s_;
  BvhRecord& out_;
  const Eigen::Index n_;
  const int channels_;
  JointRotationReport report_;
  std::vector<Eigen::Vector3d> input_;  // per row, the input's angles
  std::vector<Eigen::Quaterniond> captured_;
  RotationSpikes spikes_;
  std::vector<char> spike_;
  std::vector<std::optional<Eigen::Quaterniond>> smoothed_;
};

Result<JointRotationReport> JointCleaner::Run() {
  report_.name = joint_.name;
  report_.order = joint_.order.Name().substr(0, static_cast<size_t>(channels_));
  input_.resize(static_cast<size_t>(n_));
  captured_.resize(static_cast<size_t>(n_));
  for (Eigen::Index f = 0; f < n_; ++f) {
    input_[static_cast<size_t>(f)] = InputAngles(f);
    captured_[static_cast<size_t>(f)] =
        QuaternionFromEuler(joint_.order, input_[static_cast<size_t>(f)]);
  }
  if (Status s = FindSpikes(); !s.ok()) return s;
  if (Status s = FitForSmoothing(); !s.ok()) return s;
  WriteRows();
  return std::move(report_);
}

Status JointCleaner::FindSpikes() {
  Eigen::MatrixX4d q(n_, 4);
  for (Eigen::Index f = 0; f < n_; ++f) {
    const Eigen::Quaterniond& r = captured_[static_cast<size_t>(f)];
    q.row(f) << r.w(), r.x(), r.y(), r.z();
  }
  Result<RotationSpikes> found = FindRotationSpikes(q, options_.spikes);
  if (!found.ok())
    return Status(found.status().code(),
                  "joint '" + joint_.name + "': " + found.status().message());
  spikes_ = std::move(found).value();
  if (!options_.remove_spikes) spikes_.rows.clear();
  spike_.assign(static_cast<size_t>(n_), 0);
  for (Eigen::Index r : spikes_.rows) spike_[static_cast<size_t>(r)] = 1;
  report_.noise_sigma_deg = spikes_.noise_sigma_deg;
  report_.spike_threshold_deg = spikes_.threshold_deg;
  report_.tolerance_deg = options_.tolerance_deg.value_or(AutomaticTolerance(
      spikes_.noise_sigma_deg, static_cast<long>(n_), options_.tolerance_floor_deg));
  return Status::Ok();
}

// With `smooth`: the joint's rotation motion through the spike-free track, and R(t_k) at
// every row that is not a spike and where it is within the tolerance of the capture.
Status JointCleaner::FitForSmoothing() {
  smoothed_.assign(static_cast<size_t>(n_), std::nullopt);
  if (!options_.smooth || n_ < 2) return Status::Ok();
  std::vector<double> times(static_cast<size_t>(n_));
  for (Eigen::Index f = 0; f < n_; ++f) times[static_cast<size_t>(f)] = f * frame_time_s_;
  RotationFitOptions fit_options;
  fit_options.tolerance_deg = report_.tolerance_deg;
  fit_options.tolerance_floor_deg = options_.tolerance_floor_deg;
  Result<RotationFit> fit = FitRotation(times, spikes_.repaired_wxyz, fit_options);
  if (!fit.ok())
    return Status(fit.status().code(), "joint '" + joint_.name + "': " + fit.status().message());
  for (Eigen::Index f = 0; f < n_; ++f) {
    if (spike_[static_cast<size_t>(f)]) continue;
    const Eigen::Quaterniond r = fit->motion.Orientation(times[static_cast<size_t>(f)]);
    if (AngleBetweenDeg(r, captured_[static_cast<size_t>(f)]) <= report_.tolerance_deg)
      smoothed_[static_cast<size_t>(f)] = r;
  }
  return Status::Ok();
}

Eigen::Vector3d JointCleaner::Write(Eigen::Index f, const Eigen::Vector3d& angles) {
  Eigen::Vector3d written = input_[static_cast<size_t>(f)];
  std::vector<std::string>& text = out_.motion_text[static_cast<size_t>(f)];
  bool changed = false;
  for (int c = 0; c < channels_; ++c) {
    if (angles[c] == written[c]) continue;
    const int column = joint_.rotation_columns[static_cast<size_t>(c)];
    std::string& token = text[static_cast<size_t>(column)];
    std::string replacement = AngleText(angles[c], token);
    const double value = std::strtod(replacement.c_str(), nullptr);
    if (value == written[c]) continue;  // the file's precision holds no change
    token = std::move(replacement);
    written[c] = value;
    out_.motion(f, column) = value;
    changed = true;
  }
  if (changed) ++report_.rows_changed;
  return written;
}

void JointCleaner::WriteRows() {
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  Relation last;  // of the last row that is not a spike
  for (Eigen::Index f = 0; f < n_; ++f) {
    const size_t i = static_cast<size_t>(f);
    const Eigen::Vector3d& a = input_[i];
    const Eigen::Vector3d near = f > 0 ? previous : a;
    Eigen::Vector3d target = a;
    if (spike_[i]) {
      const Eigen::Vector4d r = spikes_.repaired_wxyz.row(f).transpose();
      target = Nearest(Eigen::Quaterniond(r[0], r[1], r[2], r[3]), near);
    } else {
      // The representation of the captured rotation this row is, against the previous row.
      Relation relation;
      Eigen::Vector3d nearest = a;
      if (options_.fix_wraps && f > 0 && MaxAbs(a - near, channels_) > options_.text_jump_deg) {
        if (channels_ == 3) {
          nearest = Nearest(captured_[i], near);
        } else {
          for (int c = 0; c < channels_; ++c)
            nearest[c] = a[c] + 360.0 * std::round((near[c] - a[c]) / 360.0);
        }
        const bool other = MaxAbs(nearest - a, channels_) > kOtherRepresentationDeg &&
                           MaxAbs(nearest - near, channels_) < MaxAbs(a - near, channels_);
        if (other) {
          relation = Relate(nearest, a, channels_);
          if (!relation.flip) {
            // Exactly the input's angles turned: no rounding of the recovery.
            for (int c = 0; c < channels_; ++c) nearest[c] = a[c] + 360.0 * relation.turns[c];
          }
        } else {
          nearest = a;
        }
      }
      if (relation != last)
        ++(relation.flip != last.flip ? report_.gimbal_flips : report_.euler_wraps);
      last = relation;
      target = nearest;
      if (smoothed_[i]) target = Nearest(*smoothed_[i], near);
    }
    const int64_t changed_before = report_.rows_changed;
    previous = Write(f, target);
    const bool changed = report_.rows_changed > changed_before;
    const double change =
        AngleBetweenDeg(QuaternionFromEuler(joint_.order, previous), captured_[i]);
    if (spike_[i]) {
      report_.spike_rows.push_back(f);
      report_.max_spike_change_deg = std::max(report_.max_spike_change_deg, change);
      continue;
    }
    report_.max_change_deg = std::max(report_.max_change_deg, change);
    if (changed && smoothed_[i]) ++report_.rows_smoothed;
    if (changed && !smoothed_[i]) ++report_.rows_rewritten;
  }
}

}  // namespace

Status BvhRotationCleanOptions::Validate() const {
  if (!(text_jump_deg > 0.0 && text_jump_deg < 360.0))
    return Invalid("text_jump_deg must be an angle in (0, 360) degrees");
  if (tolerance_deg && (!(*tolerance_deg > 0.0) || !std::isfinite(*tolerance_deg)))
    return Invalid("tolerance_deg must be a finite angle above 0 (or empty: automatic)");
  if (!(tolerance_floor_deg >= 0.0) || !std::isfinite(tolerance_floor_deg))
    return Invalid("tolerance_floor_deg must be a finite angle, >= 0");
  return spikes.Validate();
}

Result<BvhRotationClean> CleanBvhRotations(BvhRecord record,
                                           const BvhRotationCleanOptions& options) {
  if (Status s = options.Validate(); !s.ok()) return s;
  Result<Skeleton> skeleton = SkeletonFromBvh(record);
  if (!skeleton.ok()) return skeleton.status();
  const Eigen::Index rows = record.motion.rows();
  if (static_cast<Eigen::Index>(record.motion_text.size()) != rows ||
      record.motion.cols() != record.channel_count) {
    return Status(ErrorCode::kInvalidArgument,
                  "BVH rotation cleanup: the motion has " + std::to_string(rows) + " rows of " +
                      std::to_string(record.motion.cols()) + " values and " +
                      std::to_string(record.motion_text.size()) + " rows of text; expected " +
                      std::to_string(record.channel_count) + " values in every row of both");
  }
  for (size_t f = 0; f < record.motion_text.size(); ++f) {
    if (static_cast<int>(record.motion_text[f].size()) != record.channel_count) {
      return Status(ErrorCode::kInvalidArgument,
                    "BVH rotation cleanup: motion row " + std::to_string(f + 1) + " has " +
                        std::to_string(record.motion_text[f].size()) +
                        " values of text; expected " + std::to_string(record.channel_count));
    }
  }
  const double frame_time = std::strtod(record.frame_time_text.c_str(), nullptr);
  BvhRotationClean out;
  out.record = std::move(record);
  // The joints in parallel (in the caller's task arena, as CleanTake's tracks): each writes
  // only its own columns of the rows, and its report goes to its own place.
  std::vector<const SkeletonJoint*> joints;
  for (const SkeletonJoint& joint : skeleton->joints) {
    if (!joint.rotation_columns.empty()) joints.push_back(&joint);
  }
  std::vector<Result<JointRotationReport>> reports(
      joints.size(), Status(ErrorCode::kInvalidArgument, "not cleaned"));
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<size_t>(0, joints.size(), 1),
                            [&](const oneapi::tbb::blocked_range<size_t>& range) {
                              for (size_t j = range.begin(); j != range.end(); ++j) {
                                reports[j] =
                                    JointCleaner(*joints[j], options,
                                                 frame_time > 0.0 ? frame_time : 1.0, &out.record)
                                        .Run();
                              }
                            });
  for (Result<JointRotationReport>& r : reports) {
    if (!r.ok()) return r.status();
    out.joints.push_back(std::move(r).value());
  }
  return out;
}

}  // namespace mocap
