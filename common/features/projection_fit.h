#pragma once
// The projected codec's projection by PCA: the second-moment matrix of
// served feature vectors (uncentred, so P^T P f reconstructs f itself) and
// its top `rank` principal directions as the k x C projection, rows
// orthonormal, largest first. Deterministic for the same vectors in the
// same order.

#include <cstddef>

#include <Eigen/Core>

#include "actformer/config/model.pb.h"

namespace actformer::features {

class ProjectionFit {
 public:
  explicit ProjectionFit(int channels) : moment_(Eigen::MatrixXd::Zero(channels, channels)) {}
  // n vectors of channels() values each, vector-major.
  void add(const float* vectors, std::size_t n);
  int channels() const { return static_cast<int>(moment_.rows()); }
  std::size_t count() const { return count_; }

  struct Fit {
    Eigen::MatrixXf projection;  // rank x channels
    double energy_kept = 0;      // share of the second moment's trace the rows keep
  };
  Fit fit(int rank) const;

 private:
  Eigen::MatrixXd moment_;
  std::size_t count_ = 0;
};

// Writes `projection` (k x C) into `model` as its projection and projection_rank.
void set_projection(config::FeatureModel& model, const Eigen::MatrixXf& projection);

}  // namespace actformer::features
