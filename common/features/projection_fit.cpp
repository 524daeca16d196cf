#include "common/features/projection_fit.h"

#include <algorithm>

#include <Eigen/Eigenvalues>

namespace actformer::features {

void ProjectionFit::add(const float* vectors, std::size_t n) {
  const Eigen::Map<const Eigen::MatrixXf> x(vectors, channels(), static_cast<Eigen::Index>(n));
  moment_ += (x * x.transpose()).cast<double>();
  count_ += n;
}

ProjectionFit::Fit ProjectionFit::fit(int rank) const {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> pca(moment_ / static_cast<double>(std::max<std::size_t>(count_, 1)));
  const Eigen::VectorXd energy = pca.eigenvalues().reverse();  // descending
  const Eigen::MatrixXd top = pca.eigenvectors().rowwise().reverse().leftCols(rank);  // C x k, orthonormal columns
  return {top.transpose().cast<float>(), energy.head(rank).sum() / std::max(energy.sum(), 1e-30)};
}

void set_projection(config::FeatureModel& model, const Eigen::MatrixXf& projection) {
  model.clear_projection();
  model.set_projection_rank(static_cast<int>(projection.rows()));
  for (Eigen::Index r = 0; r < projection.rows(); ++r) {
    for (Eigen::Index c = 0; c < projection.cols(); ++c) model.add_projection(projection(r, c));
  }
}

}  // namespace actformer::features
