// The fit's measures of samples against Q, shared by the segmentation and the refinement
// (the closest-point pieces are curve/closest_point.h): the per-sample distances a fit
// reports, and the guarantee between samples: an upper bound of the length of Q between two
// consecutive samples' parameters, which must stay within a small factor of their chord
// plus the tolerance (a longer stretch is a loop or a hairpin the samples do not show).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "mocap/curve/bezier.h"
#include "mocap/curve/closest_point.h"

namespace mocap::internal {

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

// The same for the one interval (i, i + 1): the length bound, and the ratio.
double BetweenSampleLength(const std::vector<PowerCubic>& power,
                           const std::vector<Bezier3>& segments, const std::vector<int>& segment_of,
                           const std::vector<double>& t, size_t i);
double BetweenSampleRatio(const std::vector<PowerCubic>& power,
                          const std::vector<Bezier3>& segments, const Eigen::MatrixX3d& samples,
                          const std::vector<int>& segment_of, const std::vector<double>& t,
                          double slack_mm, size_t i);

// For every sample i (rows of `samples`, in time order, sample i on segment `segment_of[i]`
// starting from local parameter `t[i]`): `t[i]` becomes the parameter of its closest point
// on its own segment (so the samples keep their order along the path, also where it passes
// close to itself), and `distance[i]` the true distance to the path (its own segment or a
// neighbour, whichever is closer). Returns the largest distance.
double MeasureDistances(const std::vector<Bezier3>& segments, const Eigen::MatrixX3d& samples,
                        const std::vector<int>& segment_of, std::vector<double>* t,
                        std::vector<double>* distance);

}  // namespace mocap::internal
