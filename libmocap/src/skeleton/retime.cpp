#include "mocap/skeleton/retime.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "internal/number_text.h"
#include "mocap/skeleton/pose.h"
#include "mocap/skeleton/skeleton.h"

namespace mocap {
namespace {

Status Invalid(const std::string& what) {
  return Status(ErrorCode::kInvalidArgument, "retiming a BVH motion: " + what);
}

// What the steps share: the input, its skeleton and poses, and the rows written so far.
struct Retimer {
  const BvhRecord& input;
  const BvhRetiming& retiming;
  Skeleton skeleton;
  std::vector<Pose> poses;  // per input row, made as needed
  std::vector<bool> have_pose;
  BvhRecord output;

  const Pose& PoseAt(Eigen::Index row) {
    const size_t r = static_cast<size_t>(row);
    if (!have_pose[r]) {
      poses[r] = PoseFromChannels(skeleton, input.motion.row(row).transpose());
      have_pose[r] = true;
    }
    return poses[r];
  }

  bool HasMove(Eigen::Index k) const {
    return retiming.root_moves_mm.rows() > 0 &&
           retiming.root_moves_mm.row(k).cwiseAbs().maxCoeff() > retiming.zero_move_mm;
  }

  // Every root's position channels of output row k moved by the row's move.
  Status MoveRoots(Eigen::Index k) {
    for (const SkeletonJoint& joint : skeleton.joints) {
      if (joint.parent >= 0) continue;
      const auto& columns = joint.position_columns;
      if (columns[0] < 0 || columns[1] < 0 || columns[2] < 0) {
        return Invalid("root '" + joint.name +
                       "' has no X, Y and Z position channels to move it by at output frame " +
                       std::to_string(k + 1));
      }
      for (int a = 0; a < 3; ++a) {
        const int c = columns[static_cast<size_t>(a)];
        output.motion(k, c) += retiming.root_moves_mm(k, a) / skeleton.unit_mm;
        std::string& text = output.motion_text[static_cast<size_t>(k)][static_cast<size_t>(c)];
        text.clear();
        internal::AppendShortest(&text, output.motion(k, c));
      }
    }
    return Status::Ok();
  }

  // Output row k as the input's row `row`, its text included.
  void CopyRow(Eigen::Index k, Eigen::Index row) {
    output.motion.row(k) = input.motion.row(row);
    output.motion_text.push_back(input.motion_text[static_cast<size_t>(row)]);
  }

  // Output row k interpolated at the fractional input frame `source`, moved.
  Status InterpolateRow(Eigen::Index k, double source) {
    const Eigen::Index last = input.motion.rows() - 1;
    const Eigen::Index i = std::min<Eigen::Index>(static_cast<Eigen::Index>(std::floor(source)),
                                                  std::max<Eigen::Index>(last - 1, 0));
    const double s = std::clamp(source - static_cast<double>(i), 0.0, 1.0);
    const Pose pose = i < last ? InterpolatePoses(PoseAt(i), PoseAt(i + 1), s) : PoseAt(i);
    const Eigen::VectorXd near =
        k > 0 ? Eigen::VectorXd(output.motion.row(k - 1).transpose())
              : Eigen::VectorXd(input.motion.row(std::lround(std::floor(source))).transpose());
    Result<Eigen::VectorXd> row = ChannelsFromPose(skeleton, pose, near);
    if (!row.ok())
      return Invalid("output frame " + std::to_string(k + 1) + ": " + row.status().message());
    std::vector<std::string> text(static_cast<size_t>(row->size()));
    for (Eigen::Index c = 0; c < row->size(); ++c)
      internal::AppendShortest(&text[static_cast<size_t>(c)], (*row)[c]);
    output.motion.row(k) = row->transpose();
    output.motion_text.push_back(std::move(text));
    return HasMove(k) ? MoveRoots(k) : Status::Ok();
  }
};

// The record without its motion: what every output shares with the input (copied field by
// field, so that the input's rows are not copied only to be replaced).
BvhRecord WithoutMotion(const BvhRecord& record) {
  BvhRecord out;
  out.joints = record.joints;
  out.channel_count = record.channel_count;
  out.frame_time_text = record.frame_time_text;
  out.unit_mm = record.unit_mm;
  out.crlf = record.crlf;
  out.motion_crlf = record.motion_crlf;
  return out;
}

}  // namespace

Result<BvhRecord> RetimeBvhMotion(const BvhRecord& record, const BvhRetiming& retiming,
                                  std::vector<Eigen::Index>* copied_rows) {
  Result<Skeleton> skeleton = SkeletonFromBvh(record);
  if (!skeleton.ok()) return skeleton.status();
  const Eigen::Index rows = record.motion.rows();
  const Eigen::Index count = retiming.source_frames.size();
  if (rows == 0 || static_cast<Eigen::Index>(record.motion_text.size()) != rows)
    return Invalid("the input has no motion rows (or their text is missing)");
  if (retiming.root_moves_mm.rows() != 0 && retiming.root_moves_mm.rows() != count) {
    return Invalid("root_moves_mm has " + std::to_string(retiming.root_moves_mm.rows()) +
                   " rows; expected none or one per output frame (" + std::to_string(count) + ")");
  }
  Retimer r{record, retiming, std::move(skeleton).value(), {}, {}, WithoutMotion(record)};
  r.poses.resize(static_cast<size_t>(rows));
  r.have_pose.assign(static_cast<size_t>(rows), false);
  r.output.motion.resize(count, record.channel_count);
  r.output.motion_text.reserve(static_cast<size_t>(count));
  if (copied_rows != nullptr) copied_rows->assign(static_cast<size_t>(count), -1);
  for (Eigen::Index k = 0; k < count; ++k) {
    const double wanted = retiming.source_frames[k];
    if (!std::isfinite(wanted))
      return Invalid("output frame " + std::to_string(k + 1) + " has no finite source frame");
    const double source = std::clamp(wanted, 0.0, static_cast<double>(rows - 1));
    const double whole = std::round(source);
    if (std::abs(source - whole) <= retiming.whole_frame_tolerance) {
      r.CopyRow(k, static_cast<Eigen::Index>(whole));
      if (r.HasMove(k)) {
        if (Status s = r.MoveRoots(k); !s.ok()) return s;
      } else if (copied_rows != nullptr) {
        (*copied_rows)[static_cast<size_t>(k)] = static_cast<Eigen::Index>(whole);
      }
      continue;
    }
    if (Status s = r.InterpolateRow(k, source); !s.ok()) return s;
  }
  return std::move(r.output);
}

}  // namespace mocap
