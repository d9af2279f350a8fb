// Euler angles of BVH rotation channels and unit quaternions, both ways (the paper's section
// 9 names rotations as paths of quaternions). A BVH joint's rotation is
// R = R(a1, θ1) · R(a2, θ2) · R(a3, θ3) for its rotation channels a1 a2 a3 in file order,
// angles in degrees: the axes are the joint's own, each rotation about the axes already
// turned by the ones before it. Every order of three distinct axes (XYZ, XZY, YXZ, YZX, ZXY,
// ZYX) is supported.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace mocap {

// Three distinct axes in channel order: 0 is X, 1 is Y, 2 is Z.
struct EulerOrder {
  std::array<int, 3> axes{2, 1, 0};  // ZYX, the CMU files' order

  // "ZYX" and so on.
  std::string Name() const;
  // True when the axes are a permutation of X, Y and Z.
  bool IsValid() const;
};

// The six orders, XYZ first.
std::array<EulerOrder, 6> AllEulerOrders();

// R(a1, θ1) · R(a2, θ2) · R(a3, θ3) as a unit quaternion; angles in degrees, in channel order.
// Needs a valid order (MOCAP_CHECK).
Eigen::Quaterniond QuaternionFromEuler(const EulerOrder& order, const Eigen::Vector3d& angles_deg);

// The angles (degrees, channel order) of the rotation `q` (normalised here) nearest
// `near_deg`, unwrapped: of the two triples of every rotation, (θ1, θ2, θ3) and
// (θ1 + 180, 180 - θ2, θ3 + 180), each angle moved by whole turns to lie within 180 of its
// value in `near_deg`, the one with the smaller sum of squared differences. The half-angle
// sums and differences are read from the quaternion's components (well conditioned up to
// the lock, so the rotation comes back to rounding even where the angles cannot). At gimbal
// lock (θ2 within about 1e-10 degrees of ±90, where only θ1 ± θ3 is known) θ3 keeps its
// value in `near_deg` and θ1 takes the rest. Passing the previous frame's angles keeps consecutive
// frames from jumping by a turn; the default gives the triple nearest zero.
Eigen::Vector3d EulerFromQuaternion(const EulerOrder& order, const Eigen::Quaterniond& q,
                                    const Eigen::Vector3d& near_deg = Eigen::Vector3d::Zero());

// `q` or -q (the same rotation), whichever lies nearer `previous` (a non-negative dot
// product), so that a sequence of rotations never flips sign from one frame to the next.
Eigen::Quaterniond SignNearest(const Eigen::Quaterniond& q, const Eigen::Quaterniond& previous);

// Every quaternion after the first made SignNearest its predecessor.
void MakeSignsContinuous(std::vector<Eigen::Quaterniond>* rotations);

}  // namespace mocap
