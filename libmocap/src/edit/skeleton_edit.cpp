#include "mocap/edit/skeleton_edit.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>

#include "internal/number_text.h"
#include "mocap/edit/displacement.h"
#include "mocap/edit/edit_bounds.h"
#include "mocap/skeleton/forward_kinematics.h"
#include "mocap/skeleton/pose.h"

namespace mocap {
namespace {

constexpr double kPi = 3.14159265358979323846;

Status Invalid(const std::string& what) { return Status(ErrorCode::kInvalidArgument, what); }

std::string Num(double v) { return internal::NumberText(v); }

std::string VectorText(const Eigen::Vector3d& v) {
  return "[" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + "]";
}

// The edit's one joint (a rotate's may be a root; a move's may not).
Result<int> NamedJoint(const Edit& e, const Skeleton& skeleton) {
  const std::string op = EditOpName(e.op);
  if (e.markers.size() != 1) {
    return Invalid(op + " on a skeleton turns the joints above one joint; it names " +
                   (e.markers.empty() ? std::string("\"all\"")
                                      : std::to_string(e.markers.size()) + " joints") +
                   ": name one joint");
  }
  const int joint = skeleton.Find(e.markers[0]);
  if (joint < 0) return Invalid("'" + e.markers[0] + "' is not a joint of the skeleton");
  if (e.op != EditOp::kRotate && skeleton.IsRoot(joint))
    return Invalid("'" + e.markers[0] + "' is a root: a move of it moves the whole skeleton");
  return joint;
}

// The chain of an IK edit on `joint`: from its chain_root, or the default one.
Result<IkChain> ChainOf(const Edit& e, const Skeleton& skeleton, int joint) {
  const int root =
      e.chain_root.empty() ? DefaultChainRoot(skeleton, joint) : skeleton.Find(e.chain_root);
  if (root < 0) return Invalid("chain_root '" + e.chain_root + "' is not a joint of the skeleton");
  return ChainFrom(skeleton, root, joint);
}

// A rotate's axis, and a joint with rotation channels to hold the turn (a joint without any,
// such as an End Site, would drop it when written).
Status CheckRotate(const Edit& e, const Skeleton& skeleton, int joint) {
  const double norm = e.axis.norm();
  if (!(norm > 0.0) || !std::isfinite(norm))
    return Invalid("axis " + VectorText(e.axis) + " has no direction");
  const SkeletonJoint& j = skeleton.joints[static_cast<size_t>(joint)];
  if (j.rotation_axes.empty())
    return Invalid("joint '" + j.name + "' has no rotation channels to turn");
  return Status::Ok();
}

// The blend: per row, the displacement function's weight (exactly 1 at time_s's row).
struct Blend {
  PiecewiseBezier1 f;
  double scale = 1.0;  // 1 / F(x at time_s)
  TimeRange range;

  double Weight(double t) const {
    if (!(t > range.start_s && t < range.end_s)) return 0.0;
    return std::clamp(scale * f.Evaluate((t - range.start_s) / range.Width()), 0.0, 1.0);
  }
};

Result<Blend> MakeBlend(const Edit& e) {
  if (!(e.range.end_s > e.range.start_s) || !(e.time_s > e.range.start_s) ||
      !(e.time_s < e.range.end_s)) {
    return Invalid("time_s " + Num(e.time_s) + " must lie inside range_s [" + Num(e.range.start_s) +
                   ", " + Num(e.range.end_s) + "]");
  }
  if (Status s = e.options.Validate(); !s.ok()) return s;
  const double x = (e.time_s - e.range.start_s) / e.range.Width();
  Result<PiecewiseBezier1> f = PositionalDisplacement(x, e.options.shape, e.options.continuity);
  if (!f.ok()) return f.status();
  Blend b{std::move(f).value(), 1.0, e.range};
  b.scale = 1.0 / b.f.Evaluate(x);
  return b;
}

// What the steps share: the record being changed and the report.
class SkeletonEditor {
 public:
  SkeletonEditor(const Edit& e, const Skeleton& s, const Eigen::VectorXd& times, BvhRecord* r,
                 const SkeletonEditOptions& o)
      : edit_(e), skeleton_(s), times_(times), record_(r), options_(o) {}

  Status Run(int joint) {
    Result<Blend> blend = MakeBlend(edit_);
    if (!blend.ok()) return blend.status();
    blend_ = std::move(blend).value();
    report_.joint = skeleton_.joints[static_cast<size_t>(joint)].name;
    time_row_ = RowAt(edit_.time_s);
    return edit_.op == EditOp::kRotate ? Rotate(joint) : Reach(joint);
  }

  SkeletonEditReport& report() { return report_; }

 private:
  // The row at time t (within 1e-9 s), or -1.
  Eigen::Index RowAt(double t) const {
    for (Eigen::Index k = 0; k < times_.size(); ++k) {
      if (std::abs(times_[k] - t) <= 1e-9) return k;
    }
    return -1;
  }

  Pose RowPose(Eigen::Index k) const {
    return PoseFromChannels(skeleton_, record_->motion.row(k).transpose());
  }

  // The pose at time t: a row's, or the slerp of the two rows around t.
  Result<Pose> PoseAtTime(double t) const {
    if (time_row_ >= 0) return RowPose(time_row_);
    for (Eigen::Index k = 0; k + 1 < times_.size(); ++k) {
      if (times_[k] < t && t < times_[k + 1]) {
        return InterpolatePoses(RowPose(k), RowPose(k + 1),
                                (t - times_[k]) / (times_[k + 1] - times_[k]));
      }
    }
    return Invalid("time_s " + Num(t) + " s lies outside the motion's frames");
  }

  double Weight(Eigen::Index k) const { return k == time_row_ ? 1.0 : blend_.Weight(times_[k]); }

  // Row k's columns of `joints` from `pose`, values and text.
  Status WriteRow(Eigen::Index k, const Pose& pose, const std::vector<int>& joints) {
    const Eigen::VectorXd old = record_->motion.row(k).transpose();
    Result<Eigen::VectorXd> row = ChannelsFromPose(skeleton_, pose, old);
    if (!row.ok()) {
      return Invalid("frame " + std::to_string(k + 1) + " (" + Num(times_[k]) +
                     " s): " + row.status().message());
    }
    for (int j : joints) {
      for (int c : skeleton_.joints[static_cast<size_t>(j)].rotation_columns) {
        record_->motion(k, c) = (*row)[c];
        std::string& text = record_->motion_text[static_cast<size_t>(k)][static_cast<size_t>(c)];
        text.clear();
        internal::AppendShortest(&text, (*row)[c]);
      }
    }
    ++report_.frames_solved;
    return Status::Ok();
  }

  Status Rotate(int joint) {
    if (Status s = CheckRotate(edit_, skeleton_, joint); !s.ok()) return s;
    const Eigen::Vector3d axis = edit_.axis.normalized();
    const size_t j = static_cast<size_t>(joint);
    for (Eigen::Index k = 0; k < times_.size(); ++k) {
      const double angle_deg = Weight(k) * edit_.angle_deg;
      if (std::abs(angle_deg) <= options_.zero_change) continue;
      Pose pose = RowPose(k);
      pose.rotations[j] =
          (Eigen::Quaterniond(Eigen::AngleAxisd(angle_deg * kPi / 180.0, axis)) * pose.rotations[j])
              .normalized();
      if (Status s = WriteRow(k, pose, {joint}); !s.ok()) return s;
      report_.max_rotation_change_deg =
          std::max(report_.max_rotation_change_deg, std::abs(angle_deg));
    }
    return Status::Ok();
  }

  Status Reach(int joint) {
    Result<IkChain> chain = ChainOf(edit_, skeleton_, joint);
    if (!chain.ok()) return chain.status();
    report_.chain = ChainNames(skeleton_, *chain);
    Result<Pose> at_time = PoseAtTime(edit_.time_s);
    if (!at_time.ok()) return at_time.status();
    const size_t end = static_cast<size_t>(joint);
    const Eigen::Vector3d start_mm = ForwardKinematics(skeleton_, *at_time).positions_mm[end];
    const Eigen::Vector3d move =
        edit_.op == EditOp::kReach ? Eigen::Vector3d(edit_.vector_mm - start_mm) : edit_.vector_mm;
    std::optional<Pose> previous_captured, previous_solved;
    for (Eigen::Index k = 0; k < times_.size(); ++k) {
      const double w = Weight(k);
      if (w * move.norm() <= options_.zero_change) continue;
      const Pose captured = RowPose(k);
      const Eigen::Vector3d goal =
          ForwardKinematics(skeleton_, captured).positions_mm[end] + w * move;
      Pose start = captured;
      for (int c : chain->joints) {  // the previous frame's change, on this frame's rotation
        const size_t i = static_cast<size_t>(c);
        if (previous_solved) {
          start.rotations[i] = captured.rotations[i] * previous_captured->rotations[i].conjugate() *
                               previous_solved->rotations[i];
        }
      }
      Result<IkSolution> solved = SolveIk(skeleton_, *chain, captured, start, goal, options_.ik);
      if (!solved.ok()) return solved.status();
      if (Status s = WriteRow(k, solved->pose, chain->joints); !s.ok()) return s;
      report_.worst_goal_miss_mm = std::max(report_.worst_goal_miss_mm, solved->miss_mm);
      report_.max_rotation_change_deg =
          std::max(report_.max_rotation_change_deg, solved->max_rotation_change_deg);
      if (k == time_row_) report_.goal_miss_at_time_mm = solved->miss_mm;
      previous_captured = captured;
      previous_solved = solved->pose;
    }
    if (report_.goal_miss_at_time_mm > options_.reach_tolerance_mm) {
      const Eigen::Vector3d target = start_mm + move;
      const double reach = ChainReachMm(skeleton_, *chain);
      report_.warnings.push_back("'" + report_.joint + "' cannot reach " + VectorText(target) +
                                 " mm at " + Num(edit_.time_s) + " s: it stops " +
                                 Num(report_.goal_miss_at_time_mm) +
                                 " mm from it (the chain from '" + report_.chain.front() +
                                 "' reaches at most " + Num(reach) + " mm from that joint)");
    }
    return Status::Ok();
  }

  const Edit& edit_;
  const Skeleton& skeleton_;
  const Eigen::VectorXd& times_;
  BvhRecord* record_;
  const SkeletonEditOptions& options_;
  Blend blend_;
  Eigen::Index time_row_ = -1;
  SkeletonEditReport report_;
};

// The edit's bounds with the rows' span as the take, and a range that holds a row: an edit
// whose range misses every frame would change nothing, silently.
Status CheckRowsInRange(const Edit& e, const Eigen::VectorXd& times) {
  if (times.size() == 0) return Invalid("the motion has no frames to edit");
  const double first = times.minCoeff(), last = times.maxCoeff();
  EditTake take;
  take.span = {first, last};
  if (Status s = CheckEditBounds(e, take); !s.ok()) return s;
  for (Eigen::Index k = 0; k < times.size(); ++k) {
    if (times[k] > e.range.start_s && times[k] < e.range.end_s) return Status::Ok();
  }
  return Invalid("range_s [" + Num(e.range.start_s) + ", " + Num(e.range.end_s) +
                 "] s holds no frame of the take, which runs from " + Num(first) + " s to " +
                 Num(last) + " s (" + std::to_string(times.size()) +
                 " frames): the edit would change nothing; choose a range over its frames");
}

}  // namespace

bool IsSkeletonEdit(const Edit& e, const Skeleton& skeleton) {
  if (e.op == EditOp::kRotate) return true;
  if (e.op != EditOp::kSpatialTranslate && e.op != EditOp::kReach) return false;
  for (const std::string& name : e.markers) {
    const int j = skeleton.Find(name);
    if (j >= 0 && !skeleton.IsRoot(j)) return true;
  }
  return false;
}

Status CheckSkeletonEdit(const Edit& edit, const Skeleton& skeleton) {
  if (Status s = CheckEditBounds(edit); !s.ok()) return s;
  Result<int> joint = NamedJoint(edit, skeleton);
  if (!joint.ok()) return joint.status();
  if (Result<Blend> blend = MakeBlend(edit); !blend.ok()) return blend.status();
  if (edit.op == EditOp::kRotate) return CheckRotate(edit, skeleton, *joint);
  Result<IkChain> chain = ChainOf(edit, skeleton, *joint);
  return chain.ok() ? Status::Ok() : chain.status();
}

Status SkeletonEditOptions::Validate() const {
  if (Status s = ik.Validate(); !s.ok()) return s;
  if (!(zero_change >= 0.0)) return Invalid("zero_change must be at least 0");
  if (!(reach_tolerance_mm > 0.0)) return Invalid("reach_tolerance_mm must be above 0");
  return Status::Ok();
}

Result<SkeletonEditReport> ApplySkeletonEdit(const Edit& edit, const Skeleton& skeleton,
                                             const Eigen::VectorXd& edit_times_s, BvhRecord* record,
                                             const SkeletonEditOptions& options) {
  if (Status s = options.Validate(); !s.ok()) return s;
  if (!IsSkeletonEdit(edit, skeleton)) {
    return Invalid(std::string(EditOpName(edit.op)) +
                   " is not an edit of a skeleton's rotations (rotate, or a spatial_translate "
                   "or reach on one joint that is not a root)");
  }
  if (edit_times_s.size() != record->motion.rows() ||
      static_cast<Eigen::Index>(record->motion_text.size()) != record->motion.rows()) {
    return Invalid("the motion has " + std::to_string(record->motion.rows()) + " rows, " +
                   std::to_string(record->motion_text.size()) + " rows of text and " +
                   std::to_string(edit_times_s.size()) + " times; expected one each");
  }
  if (Status s = CheckRowsInRange(edit, edit_times_s); !s.ok()) return s;
  Result<int> joint = NamedJoint(edit, skeleton);
  if (!joint.ok()) return joint.status();
  SkeletonEditor editor(edit, skeleton, edit_times_s, record, options);
  if (Status s = editor.Run(*joint); !s.ok()) return s;
  return std::move(editor.report());
}

}  // namespace mocap
