// A BVH motion on a new clock: the output's frame k shows the input's skeleton at a chosen
// (fractional) input frame, every joint's rotation by slerp of the two frames around it
// (never by interpolating Euler angles), translations linearly, the angles written back in
// each joint's channel order and unwrapped. This is how a timing edit (edit/clock_map.h),
// which warps the one clock of every channel, is written as BVH.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "mocap/status.h"
#include "mocap/take/bvh_record.h"

namespace mocap {

struct BvhRetiming {
  // Per output frame, the input frame it shows: a row index of the input's motion,
  // fractional between two rows; clamped to [0, rows - 1]. Must be finite.
  Eigen::VectorXd source_frames;
  // Per output frame, a move in mm added to every root's position channels (the spatial
  // edits of the root's track: a translation of the whole skeleton). Empty: no move.
  Eigen::MatrixX3d root_moves_mm;
  // A source frame within this many frames of a whole one is that frame.
  double whole_frame_tolerance = 1e-9;
  // A move no larger than this on every axis (mm) is none: the rounding of two evaluations
  // of one motion, far below what a BVH file prints.
  double zero_move_mm = 1e-6;
};

// The record with its motion rows replaced (#source_frames rows). An output row that shows a
// whole input frame is that row as written, text included (where the input itself jumps
// from one triple to another between two rows, so does the output), its roots' position
// channels moved by the row's move if any. Every other row's rotations come from the slerp of the
// two input frames around it, each joint's angles nearest the previous output row's
// (EulerFromQuaternion), so consecutive frames never jump by a turn; its numbers are written in the
// shortest text that reads back exactly. Fails (kInvalidArgument, naming the joint and the frame)
// for a skeleton SkeletonFromBvh refuses, an input without rows, a non-finite source frame, moves
// of another length, a move on a root without position channels, or a joint with fewer than three
// rotation channels whose interpolated rotation needs the missing one.
//
// `copied_rows`, when given, receives per output row the input row it is a copy of, values and
// text, or -1 for a row interpolated or moved (so a caller can reuse what it knows of the
// input's rows, e.g. their joint positions, instead of recomputing it).
Result<BvhRecord> RetimeBvhMotion(const BvhRecord& record, const BvhRetiming& retiming,
                                  std::vector<Eigen::Index>* copied_rows = nullptr);

}  // namespace mocap
