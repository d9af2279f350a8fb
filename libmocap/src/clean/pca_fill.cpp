#include "mocap/clean/pca_fill.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace mocap {

namespace {

// The donors' centroid of a frame's coordinates (the first `donor_coords` entries).
Eigen::Vector3d Centroid(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index donor_coords) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < donor_coords; i += 3) c += x.segment<3>(i);
  return c / static_cast<double>(donor_coords / 3);
}

// Every 3-block of `x` less the donors' centroid.
Eigen::VectorXd AboutCentroid(const Eigen::Ref<const Eigen::VectorXd>& x,
                              Eigen::Index donor_coords) {
  const Eigen::Vector3d c = Centroid(x, donor_coords);
  Eigen::VectorXd out = x;
  for (Eigen::Index i = 0; i + 2 < out.size(); i += 3) out.segment<3>(i) -= c;
  return out;
}

}  // namespace

Status PcaModelOptions::Validate() const {
  if (!(variance_kept > 0.0 && variance_kept <= 1.0))
    return Status(ErrorCode::kInvalidArgument, "variance_kept must be in (0, 1]");
  if (!(min_scale_mm > 0.0) || !std::isfinite(min_scale_mm))
    return Status(ErrorCode::kInvalidArgument, "min_scale_mm must be a finite positive number");
  return Status::Ok();
}

Result<PcaModel> PcaModel::Learn(const Eigen::MatrixXd& samples, const Eigen::VectorXd& weights,
                                 const PcaModelOptions& options) {
  if (Status s = options.Validate(); !s.ok()) return s;
  const Eigen::Index cols = samples.cols(), donor_coords = cols - 3;
  if (cols < 6 || cols % 3 != 0 || weights.size() != samples.rows())
    return Status(ErrorCode::kInvalidArgument, "a PCA model needs a donor and a weight per row");
  if ((weights.array() > 0.0).count() < 2)
    return Status(ErrorCode::kInvalidArgument, "a PCA model needs two frames of positive weight");
  Eigen::MatrixXd z(samples.rows(), cols);
  for (Eigen::Index r = 0; r < samples.rows(); ++r)
    z.row(r) = AboutCentroid(samples.row(r).transpose(), donor_coords).transpose();
  const double total = weights.sum();
  PcaModel m;
  m.mean_ = (z.transpose() * weights) / total;
  z.rowwise() -= m.mean_.transpose();
  const Eigen::VectorXd var = (z.array().square().matrix().transpose() * weights) / total;
  m.scale_ = var.array().sqrt().max(options.min_scale_mm).matrix();
  z = z * m.scale_.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd cov = (z.transpose() * weights.asDiagonal() * z) / total;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  // Eigen sorts the eigenvalues increasing: the leading components are the last columns.
  const Eigen::VectorXd values = eig.eigenvalues().reverse();
  const double sum = std::max(values.sum(), 0.0), largest = std::max(values(0), 0.0);
  int k = 0;
  double kept = 0.0;
  while (k < donor_coords && k < values.size() && values(k) > 1e-12 * largest &&
         kept < options.variance_kept * sum) {
    kept += values(k);
    ++k;
  }
  m.components_ = std::max(k, 1);
  const Eigen::MatrixXd v = eig.eigenvectors().rowwise().reverse().leftCols(m.components_);
  // Least squares in the components' space: c = argmin |V_obs c - z_obs|, z_miss = V_miss c.
  const Eigen::MatrixXd v_obs = v.topRows(donor_coords), v_miss = v.bottomRows(3);
  m.predict_ = v_miss * v_obs.completeOrthogonalDecomposition().pseudoInverse();
  return m;
}

Eigen::Vector3d PcaModel::Predict(const Eigen::VectorXd& donors) const {
  const Eigen::Index donor_coords = donors.size();
  const Eigen::Vector3d c = Centroid(donors, donor_coords);
  Eigen::VectorXd z(donor_coords);
  for (Eigen::Index i = 0; i < donor_coords; i += 3) z.segment<3>(i) = donors.segment<3>(i) - c;
  z = (z - mean_.head(donor_coords)).cwiseQuotient(scale_.head(donor_coords));
  const Eigen::Vector3d miss = predict_ * z;
  return c + mean_.tail<3>() + miss.cwiseProduct(scale_.tail<3>());
}

}  // namespace mocap
