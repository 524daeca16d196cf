#include "common/features/projection_fit.h"

#include <algorithm>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "common/features/semantic_layout.h"

namespace actformer::features {
namespace {

// Top `rank` eigenvectors (columns, largest first) of a symmetric matrix, and the share of its trace they keep.
std::pair<Eigen::MatrixXd, double> top_directions(const Eigen::MatrixXd& moment, int rank) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> pca(moment);
  const Eigen::VectorXd energy = pca.eigenvalues().reverse();  // descending
  return {pca.eigenvectors().rowwise().reverse().leftCols(rank), energy.head(rank).sum() / std::max(energy.sum(), 1e-30)};
}

void append_rows(const Eigen::MatrixXf& m, google::protobuf::RepeatedField<float>* out) {
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) out->Add(m(r, c));
  }
}

}  // namespace

ProjectionFit::ProjectionFit(ProjectionObjective objective, int channels, Eigen::MatrixXd basis)
    : objective_(objective), basis_(std::move(basis)), moment_(Eigen::MatrixXd::Zero(channels, channels)) {}

ProjectionFit ProjectionFit::energy(int channels) { return ProjectionFit(ProjectionObjective::kEnergy, channels, {}); }

ProjectionFit ProjectionFit::decoded(const Eigen::MatrixXf& basis) {
  if (basis.cols() != kSemanticChannels) throw std::invalid_argument("ProjectionFit: the basis must be channels x 16");
  return ProjectionFit(ProjectionObjective::kDecoded, static_cast<int>(basis.rows()), basis.cast<double>());
}

void ProjectionFit::add(const float* vectors, std::size_t n) {
  const Eigen::Map<const Eigen::MatrixXf> x(vectors, channels(), static_cast<Eigen::Index>(n));
  count_ += n;
  if (objective_ == ProjectionObjective::kEnergy) {
    moment_ += (x * x.transpose()).cast<double>();
    weight_ += static_cast<double>(n);
    return;
  }
  const Eigen::MatrixXd xd = x.cast<double>();
  const Eigen::MatrixXd shares = (basis_.leftCols(kNumClasses).transpose() * xd).cwiseMax(0.0).cwiseMin(1.0);
  const Eigen::ArrayXd weights = 1.0 + kObjectVectorWeight * shares.colwise().sum().transpose().array().min(1.0);
  moment_ += xd * weights.matrix().asDiagonal() * xd.transpose();
  weight_ += weights.sum();
}

ProjectionFit::Fit ProjectionFit::fit(int rank) const {
  if (rank < 1 || rank > channels()) throw std::invalid_argument("ProjectionFit: rank must be in [1, channels]");
  const Eigen::MatrixXd moment = moment_ / std::max(weight_, 1e-30);
  return objective_ == ProjectionObjective::kEnergy ? fit_energy(rank, moment) : fit_decoded(rank, moment);
}

ProjectionFit::Fit ProjectionFit::fit_energy(int rank, const Eigen::MatrixXd& moment) const {
  const auto [top, kept] = top_directions(moment, rank);
  Fit fit;
  fit.projection = top.transpose().cast<float>();
  fit.energy_kept = kept;
  return fit;
}

ProjectionFit::Fit ProjectionFit::fit_decoded(int rank, const Eigen::MatrixXd& moment) const {
  const Eigen::MatrixXd decoded = basis_.transpose() * moment * basis_;  // 16 x 16
  Eigen::VectorXd scale = decoded.diagonal().cwiseMax(1e-12).cwiseSqrt().cwiseInverse();
  for (int c = 0; c < kSemanticChannels; ++c) scale(c) *= kChannelImportance[c];
  const Eigen::MatrixXd scaled_basis = basis_ * scale.asDiagonal();  // C x 16: f to scaled semantic
  const Eigen::MatrixXd scaled_decoded = scale.asDiagonal() * decoded * scale.asDiagonal();  // 16 x 16
  const auto [top, kept] = top_directions(scaled_decoded, std::min<int>(rank, kSemanticChannels));
  // P: the row space of U^T S B^T, orthonormal; beyond 16 rows, the energy's next directions.
  Eigen::MatrixXd span(channels(), rank);
  span.leftCols(top.cols()) = scaled_basis * top;
  if (rank > top.cols()) span.rightCols(rank - top.cols()) = top_directions(moment, rank).first.rightCols(rank - top.cols());
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(span);
  const Eigen::MatrixXd p = (qr.householderQ() * Eigen::MatrixXd::Identity(channels(), rank)).transpose();  // k x C
  // G = (P M P^T)^-1 P M B: least squares of s = B^T f on y = P f; a ridge
  // of 1e-9 of the mean variance keeps it finite where a direction of P
  // carries nothing.
  Eigen::MatrixXd gram = p * moment * p.transpose();
  gram.diagonal().array() += 1e-9 * std::max(gram.trace() / rank, 1e-30);
  const Eigen::MatrixXd g = gram.ldlt().solve(p * moment * basis_);  // k x 16
  const Eigen::MatrixXd r = scale.asDiagonal() * (basis_.transpose() - g.transpose() * p);  // 16 x C
  const double error = (r * moment * r.transpose()).trace() / std::max(scaled_decoded.trace(), 1e-30);
  Fit fit;
  fit.projection = p.cast<float>();
  fit.decoder = g.cast<float>();
  fit.energy_kept = kept;
  fit.decoded_error = error;
  return fit;
}

void set_projection(config::FeatureModel& model, const ProjectionFit::Fit& fit) {
  model.clear_projection();
  model.clear_projection_decoder();
  model.set_projection_rank(static_cast<int>(fit.projection.rows()));
  append_rows(fit.projection, model.mutable_projection());
  append_rows(fit.decoder, model.mutable_projection_decoder());
}

}  // namespace actformer::features
