// The motion graph S fitted with few keys: a monotone C1 cubic (MotionGraph::FromSamples)
// through a subset of the per-sample distances, knots added at the worst sample until
// every sample is within the graph's own tolerance. The input must already be
// non-decreasing (isotonic regression of the smoothed distances), so the result never runs
// backwards, and between its keys it is smoother than the samples it stays close to.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mocap/motion/motion_graph.h"
#include "mocap/motion/motion_path.h"
#include "mocap/status.h"

namespace mocap {

struct GraphFitReport {
  int keys = 0;               // knots of S
  double max_error_mm = 0.0;  // largest |S(t_i) - s_i|
  int passes = 0;             // knot insertion passes
};

struct GraphFitOptions {
  // Every sample's distance within this (mm, > 0) of S.
  double tolerance_mm = 1.0;

  // Ok, or kInvalidArgument when tolerance_mm is not a finite positive number.
  Status Validate() const;
};

struct GraphFit {
  MotionGraph graph;
  GraphFitReport report;
};

// `times_s` strictly increasing, `distances_mm` non-decreasing, one per time, at least two.
// `initial_knots`: sample indices to start from (sorted; the first and last sample are
// always knots), for instance the samples at the joints of Q.
Result<GraphFit> FitGraph(const std::vector<double>& times_s,
                          const std::vector<double>& distances_mm,
                          const std::vector<int>& initial_knots, const GraphFitOptions& options);

// The rules a motion (Q, S) keeps at and between its samples, checked after S is fitted.
struct SpaceTimeOptions {
  // FitGraph's, for every fit of S.
  GraphFitOptions graph;
  // |P(t_k) - x_k| <= tolerance_mm at every sample: where P misses, S gets a key at the
  // distance nearest to its own that brings P within `pin_fraction` of the tolerance of
  // the sample (on the way to the sample's closest point on Q, which is within the
  // tolerance), its neighbours moved out of the way so S stays non-decreasing; up to
  // `passes` passes, then the misses left are keyed at the closest points themselves.
  // Off: only the graph tolerance of FitGraph.
  bool position_guarantee = true;
  double tolerance_mm = 1.0;
  double pin_fraction = 0.95;
  int passes = 6;
  // S between samples: over each quarter of a sample interval, S's mean speed at most
  // `speed_ratio` times the largest chord speed |x_{j+1} - x_j| / (t_{j+1} - t_j) of the
  // interval and its two neighbours on either side; where it is faster, both ends of the
  // interval become keys. 0 turns the check off.
  double speed_ratio = 1.5;

  // Ok, or kInvalidArgument naming the first option out of its range: the graph's, a
  // positive tolerance_mm with the position guarantee, pin_fraction in (0, 1], passes in
  // [0, 100], speed_ratio finite and >= 0.
  Status Validate() const;
};

struct SpaceTimeReport {
  int pinned_samples = 0;        // keys put where P(t_k) missed its sample
  int speed_keys = 0;            // keys put where S was too fast between samples
  double max_error_mm = 0.0;     // largest |P(t_k) - x_k| of the final motion
  int64_t misses = 0;            // samples with |P(t_k) - x_k| > tolerance_mm
  double max_speed_ratio = 0.0;  // largest S speed over the rule's reference speed
};

struct SpaceTimeFit {
  MotionGraph graph;
  GraphFitReport report;       // of the last FitGraph
  SpaceTimeReport space_time;  // what the rules did, and how the final motion meets them
};

// FitGraph, then the rules above on the motion (path, S): `samples_mm` and `times_s` the
// samples (one row per time), `distances_mm` the non-decreasing distances S is fitted to,
// `closest_mm` each sample's own closest-point distance along the path (within the
// tolerance of the sample), `knots` the initial knots.
Result<SpaceTimeFit> FitGraphInSpaceTime(const MotionPath& path, const Eigen::MatrixX3d& samples_mm,
                                         const std::vector<double>& times_s,
                                         std::vector<double> distances_mm,
                                         const std::vector<double>& closest_mm,
                                         std::vector<int> knots, const SpaceTimeOptions& options);

}  // namespace mocap
