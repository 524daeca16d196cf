#pragma once
// The projected codec's projection P (k x C, rows orthonormal, largest
// first), fitted to served feature vectors f. Two objectives:
//
// kEnergy: PCA of the second moment of f (uncentred, so P^T P f
//   reconstructs f itself). Keeps the most of f's energy; the ego decodes
//   P f with (P B)^T. Right for a simulated model, whose f is its semantic
//   vector embedded orthonormally.
//
// kDecoded: keeps what the ego decodes, the semantic vector s = B^T f
//   (B the model's C x 16 decoding basis). Each semantic channel is scaled
//   to unit root mean square over the vectors, times its importance
//   (kChannelImportance), each
//   vector counts
//   (1 + kObjectVectorWeight * objectness), objectness the sum of its
//   decoded class shares clamped to [0, 1], as the backbone's loss counts
//   pixels. The top k principal directions U of those scaled semantic
//   vectors give the k x C map U^T S B^T; P is its row space, made
//   orthonormal. With it comes G (k x 16), the least-squares decoder of s
//   from y = P f, which the model carries as its projection_decoder. Right
//   for a learned model, whose served channels are not semantic and whose
//   energy may lie in directions the decoder reads little of.
//
// Deterministic for the same vectors in the same order.

#include <cstddef>

#include <Eigen/Core>

#include "actformer/config/model.pb.h"

namespace actformer::features {

enum class ProjectionObjective { kEnergy, kDecoded };

inline constexpr float kObjectVectorWeight = 4.f;
// Per semantic channel (semantic_layout.h): the fusion (ego/psa_fusion.cpp)
// reads neither the visible fraction nor the bias; the object's centre and
// size count 3x (chosen among six weightings by the shipped network's
// projected AP at k = 8 on intersection seed 7, which no table reports).
inline constexpr double kChannelImportance[16] = {1, 1, 1, 1, 1, 3, 3, 3, 1, 1, 1, 3, 3, 3, 0, 0};

class ProjectionFit {
 public:
  // kEnergy over vectors of `channels` values.
  static ProjectionFit energy(int channels);
  // kDecoded for a model of decoding basis `basis` (C x 16, FeatureModel::basis).
  static ProjectionFit decoded(const Eigen::MatrixXf& basis);
  static ProjectionFit of(ProjectionObjective objective, const Eigen::MatrixXf& basis) {
    return objective == ProjectionObjective::kEnergy ? energy(static_cast<int>(basis.rows())) : decoded(basis);
  }

  // n vectors of channels() values each, vector-major.
  void add(const float* vectors, std::size_t n);
  int channels() const { return static_cast<int>(moment_.rows()); }
  std::size_t count() const { return count_; }

  struct Fit {
    Eigen::MatrixXf projection;  // rank x channels, rows orthonormal
    Eigen::MatrixXf decoder;     // rank x 16 (kDecoded), empty for kEnergy
    double energy_kept = 0;      // share of the fitted second moment's trace the rows keep
    // kDecoded's residual: the weighted, scaled squared error of G^T P f
    // against B^T f, as a share of the scaled semantic vectors' own.
    double decoded_error = 0;
  };
  Fit fit(int rank) const;

 private:
  Fit fit_energy(int rank, const Eigen::MatrixXd& moment) const;
  Fit fit_decoded(int rank, const Eigen::MatrixXd& moment) const;

  ProjectionFit(ProjectionObjective objective, int channels, Eigen::MatrixXd basis);

  ProjectionObjective objective_;
  Eigen::MatrixXd basis_;   // C x 16 (kDecoded)
  Eigen::MatrixXd moment_;  // C x C, the (weighted) sum of f f^T
  double weight_ = 0;       // the sum of the vectors' weights
  std::size_t count_ = 0;
};

// Writes `fit` into `model`: its projection, projection_rank and (when the
// fit has one) projection_decoder.
void set_projection(config::FeatureModel& model, const ProjectionFit::Fit& fit);

}  // namespace actformer::features
