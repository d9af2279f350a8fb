// Closest points on cubic segments, shared by the segmentation and the refinement: Newton
// from a starting parameter (keeping only steps that bring the curve closer), a cheap box
// bound to skip segments that cannot be closer, and the per-sample distances a fit reports.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "mocap/curve/bezier.h"

namespace mocap::internal {

// One Newton step of |B(u) - p|^2 towards a stationary point, clamped to [0, 1].
double NewtonStep(const Bezier3& b, const Eigen::Vector3d& p, double u);

// Newton towards the closest point from u, accepting only steps that get closer.
double Project(const Bezier3& b, const Eigen::Vector3d& p, double u);

// Squared distance from p to the axis-aligned box around the control points (which holds
// the whole segment).
double BoxDistance2(const Bezier3& b, const Eigen::Vector3d& p);

// For every sample i (rows of `samples`, in time order, sample i on segment `segment_of[i]`
// starting from local parameter `t[i]`): `t[i]` becomes the parameter of its closest point
// on its own segment (so the samples keep their order along the path, also where it passes
// close to itself), and `distance[i]` the true distance to the path (its own segment or a
// neighbour, whichever is closer). Returns the largest distance.
double MeasureDistances(const std::vector<Bezier3>& segments, const Eigen::MatrixX3d& samples,
                        const std::vector<int>& segment_of, std::vector<double>* t, std::vector<double>* distance);

}  // namespace mocap::internal
