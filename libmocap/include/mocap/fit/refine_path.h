// Global refinement of a segmented motion path with Ceres. The segmentation fits each
// cubic on its own, between joints placed by local fits; this solves for all of a path's
// segments at once, so that every sample informs its neighbours' joints:
//
//   minimise  sum_i w_i rho(|Q(u_i) - p_i|)  over joints, tangent directions and lengths,
//
// with the continuity built into the parameters: segment k runs from joint P_k along the
// unit direction d_k (length a_k) and into P_{k+1} along d_{k+1} (length c_k), and adjacent
// segments share the joint and, except at corners, the direction, so Q stays tangent
// continuous whatever the solver does. rho is Huber's loss at `huber_sigmas` noise sigmas
// (applied as iteratively reweighted least squares), w_i the sample's weight (from the
// file's residuals, for instance).
//
// Cheap by construction: with the sample parameters u_i fixed, a segment's cost is a
// quadratic form in its four control points, so each segment's samples are folded into a
// 4x4 matrix and one 12-vector residual (exact, not an approximation) and Ceres sees one
// small residual block per segment, whatever the number of samples. The sample parameters
// are refined between solves by Newton projection onto the new curve.
//
// The segmentation's guarantees survive: where a refined segment leaves any sample further
// than the tolerance from Q, or is longer between two consecutive samples than
// `max_arc_ratio` times their chord plus the tolerance (the segmentation's rule between
// samples, SegmentPathOptions::max_arc_ratio), that segment (joints, directions and
// lengths) is put back to its segmented shape, and its neighbours are checked again, until
// nothing violates.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "mocap/fit/segment_path.h"
#include "mocap/status.h"

namespace mocap {

struct RefinePathOptions {
  // The tolerance the segmentation met (mm, > 0): a refined segment that leaves any sample
  // further than this from Q is put back. FitTrack passes the fit's.
  double tolerance_mm = 1.0;
  // The noise sigma per axis (mm, > 0), which scales the robust loss; empty (the default):
  // plain least squares. FitTrack passes the track's.
  std::optional<double> noise_sigma_mm;
  // Alternations of (closest-point parameters, robust weights, one Ceres solve).
  int rounds = 2;
  // Levenberg-Marquardt iterations per solve (with the sample parameters fixed the problem
  // is nearly linear; more iterations change the fit by less than a micrometre here).
  int max_solver_iterations = 4;
  // Huber's loss: a sample further than this many noise sigmas from Q counts linearly.
  double huber_sigmas = 2.0;
  // Weak pull of each tangent length to its segmented value (residual per mm), so that a
  // segment with too few samples to fix its inner control points keeps them.
  double length_prior = 0.1;
  // The rule between samples kept after the solve (0 turns it off); FitTrack passes the
  // segmentation's.
  double max_arc_ratio = 1.5;

  // Ok, or kInvalidArgument naming the first option out of its range: tolerance_mm and a
  // given noise_sigma_mm finite and > 0, rounds in [0, 100] (0: no refinement),
  // max_solver_iterations in [1, 1000], huber_sigmas > 0, length_prior and max_arc_ratio
  // finite and >= 0.
  Status Validate() const;
};

struct RefineReport {
  double cost_before = 0.0;  // weighted sum of squared distances (mm^2), before and after
  double cost_after = 0.0;
  int solver_iterations = 0;       // over all rounds
  int reverted_segments = 0;       // put back to keep the tolerance or the rule between samples
  int loop_reverted_segments = 0;  // of them, those put back for the rule between samples
  // How Ceres's last solve ended: its termination type ("CONVERGENCE", "NO_CONVERGENCE",
  // "FAILURE", ...; empty when no solve ran) and its message.
  std::string termination;
  std::string solver_message;
};

struct RefinedPath {
  // The segmentation with the refined path, its sample parameters, distances, max error and
  // largest arc ratio between samples (segment_of unchanged).
  PathSegmentation segmentation;
  RefineReport report;
};

// Refines `segmentation` (from SegmentPath on the same samples, `samples_mm` #samples by 3).
// `weights`: empty (all 1) or one positive weight per sample. Errors: options out of range
// (RefinePathOptions::Validate), a segmentation of other samples, a weight count that is
// not the sample count.
Result<RefinedPath> RefinePath(const Eigen::MatrixX3d& samples_mm, PathSegmentation segmentation,
                               const std::vector<double>& weights,
                               const RefinePathOptions& options);

}  // namespace mocap
