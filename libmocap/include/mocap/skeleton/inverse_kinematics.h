// Inverse kinematics on one chain of a skeleton: the rotations of the joints from a chain
// root down to an end joint's parent, solved with Ceres so that the end joint reaches a goal
// while the rotations change as little as possible. Bones keep their lengths exactly: only
// rotations change (docs/ik.md).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mocap/skeleton/pose.h"
#include "mocap/skeleton/skeleton.h"
#include "mocap/status.h"

namespace mocap {

// The joints whose rotations move `end` with the chain root at the top: `joints` from the
// root down to end's parent, each the parent of the next.
struct IkChain {
  std::vector<int> joints;
  int end = -1;
};

// The default chain root of `end`: walk up from end's parent while the joint's parent has
// exactly one child, so the walk stops at the joint whose parent is a branch point (the
// limb's first joint, never the spine above it), or at a root; then, while that joint sits
// on its parent (a zero offset: a trunk bone to the limb such as CMU's LHipJoint or
// LeftCollar) and is not end's parent, step down to the next joint of the chain: the hip
// or the shoulder. -1 for a root `end`.
int DefaultChainRoot(const Skeleton& skeleton, int end);

// The chain from `chain_root` (an ancestor of `end`, not `end` itself) down to end's parent.
// Fails (kInvalidArgument) naming both joints when chain_root is not above end, or naming
// the joint when one in the chain has one or two rotation channels (the solve turns a joint
// about any axis; a joint without rotation channels stays as it is).
Result<IkChain> ChainFrom(const Skeleton& skeleton, int chain_root, int end);

// The joints' names, root first.
std::vector<std::string> ChainNames(const Skeleton& skeleton, const IkChain& chain);

// The longest distance `end` can be from the chain root's position: the sum of the bones'
// lengths below it (mm).
double ChainReachMm(const Skeleton& skeleton, const IkChain& chain);

struct IkOptions {
  // Weight of the regulariser: each chain joint adds sqrt(weight) * L * theta to the
  // residuals, theta the rotation (radians, as a rotation vector) from its captured
  // rotation and L the chain's reach in mm, against the goal's miss in mm. Small: it only
  // chooses among the poses that reach the goal (> 0).
  double regularization_weight = 1e-2;
  // Weight of the same term toward the start pose's rotations (the previous frame's change
  // carried onto this frame): it keeps consecutive frames' solutions together where the
  // goal alone leaves a choice (a straight knee may bend any way). 0: off (>= 0).
  double continuity_weight = 0.1;
  // After the regularised solve, a solve of the goal alone from its result removes the
  // miss the regulariser left; it stops when the miss is below this (mm, > 0).
  double goal_tolerance_mm = 1e-9;
  // Levenberg–Marquardt iterations per solve (>= 1).
  int max_iterations = 100;

  // Ok, or kInvalidArgument naming the first field out of its range.
  Status Validate() const;
};

struct IkSolution {
  Pose pose;                             // the start pose with the chain's rotations solved
  double miss_mm = 0.0;                  // |end's position - goal| in the solved pose
  double max_rotation_change_deg = 0.0;  // largest angle from a captured to a solved rotation
  int iterations = 0;                    // both solves'
  std::string solver_message;            // Ceres's, of the last solve
};

// Solves the chain's rotations so that `chain.end` is at `goal_mm` (world, mm), nearest
// `captured`'s rotations (the regulariser), starting from `start`'s (a warm start: the
// previous frame's solution), held near them by options.continuity_weight. Every other rotation and
// every translation is `captured`'s. When the goal is out of reach the end stops as close as the
// solve gets (`miss_mm` says how close). Fails only for options that do not validate or poses of
// the wrong size.
Result<IkSolution> SolveIk(const Skeleton& skeleton, const IkChain& chain, const Pose& captured,
                           const Pose& start, const Eigen::Vector3d& goal_mm,
                           const IkOptions& options = {});

}  // namespace mocap
