#pragma once
// ActFormer's selection head, evaluated the scalable way (docs/ARCHITECTURE.md).
// The first layer is split, W1 [q; pe] = W1q q + W1p pe, so the
// per-query part (W1q q, once per cell) and the per-camera part (W1p pe + b1,
// once per camera) are computed once and pairs cost one hidden-width pass
// (with ReLU) or, without ReLU, one scalar add: the head collapses to
// logit = u . q + c_cam with u = W1q^T w2 and c_cam = w2 . (W1p pe + b1) + b2.
// A pair is kept iff logit > log(eps / (1 - eps)), i.e. sigmoid > eps.

#include <vector>

#include <Eigen/Core>

#include "actformer/config/selector.pb.h"
#include "common/core/status.h"

namespace actformer::selection {

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The threshold on the logit that equals sigmoid(logit) > eps.
float logit_threshold(double eps);

class ActiveMlp {
 public:
  // Checks every dimension; the message names the field.
  static Result<ActiveMlp> create(const config::SelectorWeights& weights);
  // Random weights of the given shape (tests and benchmarks).
  static ActiveMlp random(int query_dim, int pose_dim, int hidden_dim, bool relu, uint64_t seed);

  // PE of a 4x4 ego-to-image matrix.
  Eigen::VectorXf pose_embedding(const Eigen::Matrix4d& ego_to_image) const;

  // Per-query precomputation for all queries: queries is query_dim x n.
  // Without ReLU: 1 x n (u . q); with ReLU: hidden x n (W1q q).
  Eigen::MatrixXf query_terms(const Eigen::MatrixXf& queries) const;
  // Per-camera precomputation: without ReLU 1 value, with ReLU hidden values.
  Eigen::VectorXf camera_terms(const Eigen::VectorXf& pose_embedding) const;
  // The logit of pair (query column `q`, camera terms).
  float pair_logit(const Eigen::MatrixXf& query_terms, Eigen::Index q, const Eigen::VectorXf& camera_terms) const;

  // The reference way: the full concat MLP on one pair.
  float naive_logit(const Eigen::VectorXf& query, const Eigen::VectorXf& pose_embedding) const;

  int query_dim() const { return query_dim_; }
  int pose_dim() const { return pose_dim_; }
  bool relu() const { return relu_; }

 private:
  ActiveMlp() = default;
  void precompute();

  int query_dim_ = 0, pose_dim_ = 0, hidden_ = 0;
  bool relu_ = false;
  RowMatrixXf w1_;  // hidden x (query + pose)
  Eigen::VectorXf b1_, w2_;
  float b2_ = 0;
  RowMatrixXf pose_weight_;  // pose_dim x 16
  Eigen::VectorXf pose_bias_;
  // Derived.
  RowMatrixXf w1q_, w1p_;
  Eigen::RowVectorXf u_;  // w2^T W1q
};

}  // namespace actformer::selection
