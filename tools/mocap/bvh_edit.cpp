#include "bvh_edit.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "mocap/io/bvh.h"
#include "mocap/motion/resample.h"
#include "mocap/skeleton/retime.h"
#include "mocap/skeleton/skeleton.h"

namespace mocap::tool {
namespace {

bool IsRootName(const BvhRecord& record, const std::string& name) {
  for (const BvhJoint& j : record.joints) {
    if (j.name == name) return j.parent < 0;
  }
  return false;
}

// The first joint that is not a root among the names (all joints for none), or "".
std::string FirstPlacedJoint(const BvhRecord& record, const std::vector<std::string>& names) {
  if (names.empty()) {
    for (const BvhJoint& j : record.joints) {
      if (j.parent >= 0) return j.name;
    }
    return "";
  }
  for (const std::string& n : names) {
    if (!IsRootName(record, n)) return n;
  }
  return "";
}

// The motion covering time t among a marker's pieces, or nullptr.
const Motion* PieceAt(const MarkerMotions& m, double t) {
  for (const Motion& p : m.pieces) {
    if (p.StartTime() <= t && t <= p.EndTime()) return &p;
  }
  return nullptr;
}

const MarkerMotions* FindMarker(const std::vector<MarkerMotions>& markers,
                                const std::string& name) {
  for (const MarkerMotions& m : markers) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

// The take's tracks: the joints' positions of its BVH motion (the reader's FK), each row
// computed unless `known(k)` gives a take and row whose tracks already hold the positions
// of the very same motion numbers (the reader fills them by the same FK); (out, k): row k
// is right as it is.
template <typename Known>
void PlaceJoints(Take* out, Known known) {
  const int64_t count = out->bvh->motion.rows();
  for (int64_t k = 0; k < count; ++k) {
    const auto [from, row] = known(k);
    if (from == out && row == k) continue;  // already right
    if (from != nullptr) {
      for (size_t j = 0; j < out->tracks.size() && j < from->tracks.size(); ++j)
        out->tracks[j].positions_mm.row(k) = from->tracks[j].positions_mm.row(row);
      continue;
    }
    const std::vector<Eigen::Vector3d> p =
        BvhJointPositions(*out->bvh, out->bvh->motion.row(k).transpose());
    for (size_t j = 0; j < p.size() && j < out->tracks.size(); ++j)
      out->tracks[j].positions_mm.row(k) = p[j].transpose();
  }
}

}  // namespace

Status CheckEditsWritableAsBvh(const std::vector<Edit>& edits,
                               const std::vector<AppliedEdit>& applied, const Take& take) {
  const BvhRecord& record = *take.bvh;
  std::optional<size_t> reach;  // the first reach written by IK
  for (size_t i = 0; i < edits.size() && i < applied.size(); ++i) {
    const Edit& e = edits[i];
    if (applied[i].timing) continue;
    const std::string what = fmt::format("edit {} ({})", i, EditOpName(e.op));
    if (applied[i].duration_change_s != 0.0) {
      return Status(ErrorCode::kInvalidArgument,
                    fmt::format("{}: it changes the duration of the joints it moves by {} s, but "
                                "one clock runs every channel of a BVH file; keep the duration, "
                                "or write a marker format (.trc, .csv)",
                                what, applied[i].duration_change_s));
    }
    if (applied[i].skeleton) {
      if (e.op == EditOp::kReach && !reach) reach = i;
      continue;
    }
    if (reach && applied[i].moves_root) {
      return Status(ErrorCode::kInvalidArgument,
                    fmt::format("{}: it moves the skeleton by its root after the reach of edit {}, "
                                "whose target would not move with it (a BVH output writes the "
                                "root's moves before the IK): put the move before the reach",
                                what, *reach));
    }
    // A move of every joint by the root's move is a translation of the skeleton.
    const bool rigid = e.op == EditOp::kSpatialTranslate || e.op == EditOp::kReach;
    if (rigid && e.markers.empty()) continue;
    const std::string joint = FirstPlacedJoint(record, e.markers);
    if (joint.empty()) continue;  // roots only
    const char* article =
        e.op == EditOp::kArcLengthScale || e.op == EditOp::kTimeArcLengthScale ? "an" : "a";
    return Status(
        ErrorCode::kInvalidArgument,
        fmt::format("{}: {} {} on '{}' would move a joint that the BVH's rotations place, and "
                    "only a spatial_translate or reach of one joint (by inverse kinematics) or a "
                    "rotate turns them; write a marker format (.trc, .csv) to get the moved "
                    "positions",
                    what, article, EditOpName(e.op), joint));
  }
  return Status::Ok();
}

Eigen::VectorXd BvhSourceFrames(const Take& take, const ClockMap& clock, int64_t count) {
  Eigen::VectorXd frames(count);
  for (int64_t k = 0; k < count; ++k)
    frames[k] = (clock(take.Time(k)) - take.StartTime()) * take.frame_rate_hz;
  return frames;
}

Result<Take> EditedBvhTake(const Take& take, const std::vector<MarkerMotions>& fitted,
                           const std::vector<MarkerMotions>& edited, const ClockMap& clock,
                           bool root_moved, int64_t count) {
  const BvhRecord& record = *take.bvh;
  const double rate = take.frame_rate_hz;
  BvhRetiming retiming;
  retiming.source_frames = BvhSourceFrames(take, clock, count);
  if (root_moved) {
    retiming.root_moves_mm = Eigen::MatrixX3d::Zero(count, 3);
    // The spatial edits of the (first) root's track: its edited motion at t_k minus the
    // fitted one at the time the frame shows.
    const BvhJoint* root = nullptr;
    for (const BvhJoint& j : record.joints) {
      if (j.parent < 0) {
        root = &j;
        break;
      }
    }
    const MarkerMotions* before = root ? FindMarker(fitted, root->name) : nullptr;
    const MarkerMotions* after = root ? FindMarker(edited, root->name) : nullptr;
    if (before == nullptr || after == nullptr)
      return Status(ErrorCode::kInvalidArgument, "the BVH root has no fitted motion to move");
    std::vector<const Motion*> pieces;
    for (const Motion& p : after->pieces) pieces.push_back(&p);
    const Eigen::MatrixX3d moved =
        ResamplePieces(pieces, FrameTimes{take.StartTime(), rate, count});
    for (int64_t k = 0; k < count; ++k) {
      const double u = std::clamp(clock(take.Time(k)), take.StartTime(), take.EndTime());
      const Motion* original = PieceAt(*before, u);
      if (original == nullptr || !moved.row(k).allFinite()) {
        return Status(ErrorCode::kInvalidArgument,
                      fmt::format("the root '{}' has no edited motion at output frame {} ({} s) "
                                  "to move the skeleton by",
                                  root->name, k + take.frame_number_base, take.Time(k)));
      }
      retiming.root_moves_mm.row(k) = moved.row(k) - original->Position(u).transpose();
    }
  }
  std::vector<Eigen::Index> copied;
  Result<BvhRecord> retimed = RetimeBvhMotion(record, retiming, &copied);
  if (!retimed.ok()) return retimed.status();
  Take out = CopyWithoutBvh(take);
  out.bvh = std::move(retimed).value();
  for (size_t j = 0; j < out.tracks.size(); ++j) {
    Track& track = out.tracks[j];
    if (track.positions_mm.rows() != count) track.positions_mm.resize(count, 3);
    if (track.residuals.size() > 0) track.residuals = Eigen::VectorXd::Zero(count);
  }
  // A row copied from the input (RetimeBvhMotion's `copied_rows`) has the input's joint
  // positions, when the tracks are the joints' (the reader's forward kinematics of that
  // row); any other row gets its own.
  const bool tracks_are_joints =
      take.tracks.size() == record.joints.size() && take.FrameCount() == record.motion.rows();
  PlaceJoints(&out, [&](int64_t k) {
    const Eigen::Index row = copied[static_cast<size_t>(k)];
    const bool known = tracks_are_joints && row >= 0;
    // Out's tracks start as the input's: a row copied onto its own index is right already.
    const Take* from = !known ? nullptr : (row == k && count == take.FrameCount() ? &out : &take);
    return std::pair<const Take*, Eigen::Index>(from, row);
  });
  return out;
}

Status ApplyEditForBvh(const Edit& e, const Take& take, std::vector<MarkerMotions>* markers,
                       std::vector<std::string>* warnings, BvhEditTrail* trail,
                       double* duration_change_s, std::vector<RemovedSamples>* removed) {
  if (!take.bvh && (e.op == EditOp::kRotate || !e.chain_root.empty())) {
    return Status(ErrorCode::kInvalidArgument,
                  fmt::format("{} names a joint of a skeleton, but this take has markers, not "
                              "joints (a BVH take has them)",
                              e.op == EditOp::kRotate ? "rotate turns a joint: it" : "chain_root"));
  }
  if (duration_change_s != nullptr) *duration_change_s = 0.0;
  std::optional<Skeleton> skeleton;
  if (take.bvh) {
    Result<Skeleton> s = SkeletonFromBvh(*take.bvh);
    if (!s.ok()) return s.status();
    skeleton = std::move(s).value();
    // The joint, its chain and the axis checked now, so the error names the edit list.
    if (IsSkeletonEdit(e, *skeleton)) {
      if (Status c = CheckSkeletonEdit(e, *skeleton); !c.ok()) return c;
    }
  }
  if (e.op == EditOp::kRotate) {  // written into the BVH motion later (ApplySkeletonEdits)
    trail->applied.push_back({false, 0.0, true, trail->clock.size(), false});
    return Status::Ok();
  }
  double change = 0.0;
  std::optional<TimeWarp> warp;
  Status s = e.op == EditOp::kRemoveSamples
                 ? RemoveSamples(e, take, markers, warnings, {}, removed)
                 : ApplyEdit(e, take.frame_rate_hz, markers, warnings, &change, &warp);
  if (!s.ok()) return s;
  if (duration_change_s != nullptr) *duration_change_s = change;
  AppliedEdit applied{warp.has_value(), change, false, trail->clock.size(), false};
  if (!warp && skeleton) {
    applied.skeleton = IsSkeletonEdit(e, *skeleton);
    if (!e.chain_root.empty() && !applied.skeleton) {
      return Status(ErrorCode::kInvalidArgument,
                    fmt::format("chain_root '{}' names the chain of a move of one joint by "
                                "inverse kinematics, but this edit moves {}",
                                e.chain_root,
                                e.markers.empty() ? "the whole skeleton (\"all\")" : "roots only"));
    }
  }
  if (warp) {
    trail->clock.Append(std::move(warp).value());
  } else if (take.bvh && !applied.skeleton) {
    bool names_root = e.markers.empty();
    for (const std::string& name : e.markers)
      names_root = names_root || IsRootName(*take.bvh, name);
    applied.moves_root = names_root;
    trail->root_moved = trail->root_moved || names_root;
  }
  trail->applied.push_back(applied);
  return Status::Ok();
}

Status ApplySkeletonEdits(const std::vector<Edit>& edits, const BvhEditTrail& trail, Take* out,
                          std::vector<SkeletonEditDone>* done) {
  if (!trail.HasSkeletonEdits()) return Status::Ok();
  Result<Skeleton> skeleton = SkeletonFromBvh(*out->bvh);
  if (!skeleton.ok()) return skeleton.status();
  const Eigen::Index rows = out->bvh->motion.rows();
  const Eigen::MatrixXd before = out->bvh->motion;  // what the tracks show
  Eigen::VectorXd times(rows);
  for (size_t i = 0; i < edits.size() && i < trail.applied.size(); ++i) {
    const AppliedEdit& a = trail.applied[i];
    if (!a.skeleton) continue;
    for (Eigen::Index k = 0; k < rows; ++k)
      times[k] = trail.clock.Through(out->Time(k), a.warps_before);
    Result<SkeletonEditReport> report = ApplySkeletonEdit(edits[i], *skeleton, times, &*out->bvh);
    if (!report.ok()) {
      return Status(
          report.status().code(),
          fmt::format("edit {} ({}): {}", i, EditOpName(edits[i].op), report.status().message()));
    }
    done->push_back({i, std::move(report).value()});
  }
  PlaceJoints(out, [&](int64_t k) {
    const bool same = before.row(k) == out->bvh->motion.row(k);
    return std::pair<const Take*, Eigen::Index>(same ? out : nullptr, k);
  });
  return Status::Ok();
}

Result<Take> EditedBvhOutput(const std::vector<Edit>& edits, const BvhEditTrail& trail,
                             const Take& take, const std::vector<MarkerMotions>& fitted,
                             const std::vector<MarkerMotions>& edited, int64_t count,
                             std::vector<std::string>* warnings,
                             std::vector<SkeletonEditDone>* skeleton) {
  if (Status s = CheckEditsWritableAsBvh(edits, trail.applied, take); !s.ok()) return s;
  for (size_t i = 0; i < edits.size(); ++i) {
    if (trail.applied[i].timing && !edits[i].markers.empty()) {
      warnings->push_back(fmt::format(
          "edit {} ({}) names joints, but one clock runs every channel of a BVH file: the "
          "whole skeleton is retimed",
          i, EditOpName(edits[i].op)));
    }
  }
  Result<Take> out = EditedBvhTake(take, fitted, edited, trail.clock, trail.root_moved, count);
  if (!out.ok()) return out;
  std::vector<SkeletonEditDone> done;
  if (Status s = ApplySkeletonEdits(edits, trail, &*out, &done); !s.ok()) return s;
  if (skeleton != nullptr) {
    *skeleton = std::move(done);
    return out;
  }
  for (const SkeletonEditDone& d : done) {
    for (const std::string& w : d.report.warnings)
      warnings->push_back(
          fmt::format("edit {} ({}): {}", d.edit_index, EditOpName(edits[d.edit_index].op), w));
  }
  return out;
}

}  // namespace mocap::tool
