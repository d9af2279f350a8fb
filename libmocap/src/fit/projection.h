// Closest points on cubic segments, shared by the segmentation and the refinement: Newton
// from a starting parameter (keeping only steps that bring the curve closer), a cheap box
// bound to skip segments that cannot be closer, and the per-sample distances a fit reports.
// Also the guarantee between samples: an upper bound of the length of Q between two
// consecutive samples' parameters, which must stay within a small factor of their chord
// plus the tolerance (a longer stretch is a loop or a hairpin the samples do not show).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "mocap/curve/bezier.h"

namespace mocap::internal {

// The cubic Bernstein basis.
inline double B0(double u) {
  const double s = 1 - u;
  return s * s * s;
}
inline double B1(double u) {
  const double s = 1 - u;
  return 3 * u * s * s;
}
inline double B2(double u) {
  const double s = 1 - u;
  return 3 * u * u * s;
}
inline double B3(double u) { return u * u * u; }

// A cubic in power form, c0 + c1 u + c2 u^2 + c3 u^3: the cheapest to evaluate with its
// derivatives in the inner loops (the Bezier form stays the stored one).
struct PowerCubic {
  Eigen::Vector3d c0, c1, c2, c3;

  explicit PowerCubic(const Bezier3& b)
      : c0(b.b[0]),
        c1(3.0 * (b.b[1] - b.b[0])),
        c2(3.0 * (b.b[2] - 2.0 * b.b[1] + b.b[0])),
        c3(b.b[3] - 3.0 * b.b[2] + 3.0 * b.b[1] - b.b[0]) {}

  Eigen::Vector3d Evaluate(double u) const { return c0 + u * (c1 + u * (c2 + u * c3)); }
  Eigen::Vector3d Derivative(double u) const { return c1 + u * (2.0 * c2 + 3.0 * u * c3); }
};

// An upper bound of the length of the cubic between parameters u0 and u1 (either order):
// the length of the control polygon of that piece of it, whose control points are
// B(u0), B(u0) + h B'(u0) / 3, B(u1) - h B'(u1) / 3 and B(u1) with h = u1 - u0.
inline double PieceLengthBound(const PowerCubic& b, double u0, double u1) {
  if (u1 < u0) std::swap(u0, u1);
  const double h = u1 - u0;
  const Eigen::Vector3d p0 = b.Evaluate(u0), p3 = b.Evaluate(u1);
  const Eigen::Vector3d d0 = (h / 3.0) * b.Derivative(u0), d3 = (h / 3.0) * b.Derivative(u1);
  return d0.norm() + (p3 - d3 - p0 - d0).norm() + d3.norm();
}

// Per interval between consecutive samples (i, i + 1): the length bound of Q between the
// parameters (segment_of, t) of the two, over their chord plus `slack_mm` (the tolerance:
// see SegmentPathOptions::max_arc_ratio). `bound` (if given) gets the lengths. Samples on
// segments further apart count the polygons of the segments between.
std::vector<double> BetweenSampleRatios(const std::vector<PowerCubic>& power,
                                        const std::vector<Bezier3>& segments,
                                        const Eigen::MatrixX3d& samples,
                                        const std::vector<int>& segment_of,
                                        const std::vector<double>& t, double slack_mm,
                                        std::vector<double>* bound = nullptr);

// One Newton step of |B(u) - p|^2 towards a stationary point, clamped to [0, 1].
inline double NewtonStep(const PowerCubic& b, const Eigen::Vector3d& p, double u) {
  const Eigen::Vector3d d = b.Evaluate(u) - p;
  const Eigen::Vector3d d1 = b.c1 + u * (2.0 * b.c2 + 3.0 * u * b.c3);
  const Eigen::Vector3d d2 = 2.0 * b.c2 + 6.0 * u * b.c3;
  const double num = d.dot(d1), den = d1.dot(d1) + d.dot(d2);
  if (!(std::abs(den) > 0)) return u;
  return std::clamp(u - num / den, 0.0, 1.0);
}

// Newton towards the closest point from u, accepting only steps that get closer;
// `distance2` (if given) gets the squared distance there.
double Project(const PowerCubic& b, const Eigen::Vector3d& p, double u,
               double* distance2 = nullptr);

// Squared distance from p to the axis-aligned box around the control points (which holds
// the whole segment).
double BoxDistance2(const Bezier3& b, const Eigen::Vector3d& p);

// For every sample i (rows of `samples`, in time order, sample i on segment `segment_of[i]`
// starting from local parameter `t[i]`): `t[i]` becomes the parameter of its closest point
// on its own segment (so the samples keep their order along the path, also where it passes
// close to itself), and `distance[i]` the true distance to the path (its own segment or a
// neighbour, whichever is closer). Returns the largest distance.
double MeasureDistances(const std::vector<Bezier3>& segments, const Eigen::MatrixX3d& samples,
                        const std::vector<int>& segment_of, std::vector<double>* t,
                        std::vector<double>* distance);

}  // namespace mocap::internal
