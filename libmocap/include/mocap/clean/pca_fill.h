// A linear model of how one marker moves with its donors, learnt from the take itself, in
// the manner of Gloersen & Federolf 2016 (PLoS ONE 11(3) e0152616: the markers'
// coordinates per frame, centred and normalised; a principal component analysis; the
// missing coordinates found from the visible ones by least squares in the space of the
// leading components), with the frames weighted toward the gap as Tits et al. 2018 (PLoS
// ONE 13(7) e0199744) weight theirs. Each frame is first expressed about the donors'
// centroid, so that the model learns the body's shape and not where it walked.
// Used by fill.h's "pca" fills; written from the papers' description.
#pragma once

#include <Eigen/Core>

#include "mocap/status.h"

namespace mocap {

struct PcaModelOptions {
  // The leading components kept: the fewest whose weighted variance reaches this share of
  // the total (and none whose variance is below 1e-12 of the largest).
  double variance_kept = 0.999;
  // Each coordinate is divided by its weighted standard deviation, at least this (mm).
  double min_scale_mm = 0.1;

  // Ok, or kInvalidArgument: variance_kept in (0, 1], min_scale_mm finite and > 0.
  Status Validate() const;
};

// Predicts the last three coordinates of a frame (the target marker) from the others (its
// donors' positions, three per donor).
class PcaModel {
 public:
  // From `samples` (one frame a row: donor coordinates, then the target's three; all
  // finite) and a weight per row (>= 0, some > 0). Fails with kInvalidArgument when there
  // are fewer than two rows of positive weight or no donor (under 6 columns).
  static Result<PcaModel> Learn(const Eigen::MatrixXd& samples, const Eigen::VectorXd& weights,
                                const PcaModelOptions& options = {});
  // The target's position at a frame whose donor coordinates are `donors` (3 per donor).
  Eigen::Vector3d Predict(const Eigen::VectorXd& donors) const;
  int components() const { return components_; }

 private:
  Eigen::VectorXd mean_, scale_;  // of the centred coordinates
  Eigen::MatrixXd predict_;       // 3 by donor coordinates, on normalised coordinates
  int components_ = 0;
};

}  // namespace mocap
