#include "common/selection/active_mlp.h"

#include <cmath>
#include <random>

namespace actformer::selection {
namespace {

template <class M>
Status fill(const google::protobuf::RepeatedField<float>& values, Eigen::Index rows, Eigen::Index cols, const char* field,
            M& out) {
  if (values.size() != rows * cols) {
    return Status::invalid_argument(std::string("selector weights: ") + field + " needs " + std::to_string(rows * cols) +
                                    " values, got " + std::to_string(values.size()));
  }
  for (float v : values) {
    if (!std::isfinite(v)) return Status::invalid_argument(std::string("selector weights: ") + field + " is not finite");
  }
  out = Eigen::Map<const RowMatrixXf>(values.data(), rows, cols);
  return Status::ok();
}

}  // namespace

float logit_threshold(double eps) { return static_cast<float>(std::log(eps / (1.0 - eps))); }

Result<ActiveMlp> ActiveMlp::create(const config::SelectorWeights& w) {
  if (w.query_dim() < 1 || w.pose_dim() < 1 || w.hidden_dim() < 1) {
    return Status::invalid_argument("selector weights: dimensions must be positive");
  }
  if (w.has_eps() && !(w.eps() > 0 && w.eps() < 1)) return Status::invalid_argument("selector weights: eps must lie in (0, 1)");
  ActiveMlp mlp;
  mlp.query_dim_ = w.query_dim();
  mlp.pose_dim_ = w.pose_dim();
  mlp.hidden_ = w.hidden_dim();
  mlp.relu_ = w.relu();
  RowMatrixXf b1, w2, pose_bias;
  for (Status s : {fill(w.w1(), mlp.hidden_, mlp.query_dim_ + mlp.pose_dim_, "w1", mlp.w1_), fill(w.b1(), mlp.hidden_, 1, "b1", b1),
                   fill(w.w2(), mlp.hidden_, 1, "w2", w2), fill(w.pose_weight(), mlp.pose_dim_, 16, "pose_weight", mlp.pose_weight_),
                   fill(w.pose_bias(), mlp.pose_dim_, 1, "pose_bias", pose_bias)}) {
    if (!s.is_ok()) return s;
  }
  mlp.b1_ = b1.col(0);
  mlp.w2_ = w2.col(0);
  mlp.pose_bias_ = pose_bias.col(0);
  mlp.b2_ = w.b2();
  mlp.precompute();
  return mlp;
}

ActiveMlp ActiveMlp::random(int query_dim, int pose_dim, int hidden_dim, bool relu, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal(0.f, 1.f);
  auto random_matrix = [&](int rows, int cols, float scale) {
    RowMatrixXf m(rows, cols);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = scale * normal(rng);
    return m;
  };
  ActiveMlp mlp;
  mlp.query_dim_ = query_dim;
  mlp.pose_dim_ = pose_dim;
  mlp.hidden_ = hidden_dim;
  mlp.relu_ = relu;
  mlp.w1_ = random_matrix(hidden_dim, query_dim + pose_dim, 1.f / std::sqrt(float(query_dim + pose_dim)));
  mlp.b1_ = random_matrix(hidden_dim, 1, 0.1f).col(0);
  mlp.w2_ = random_matrix(hidden_dim, 1, 1.f / std::sqrt(float(hidden_dim))).col(0);
  mlp.b2_ = 0.1f * normal(rng);
  mlp.pose_weight_ = random_matrix(pose_dim, 16, 0.25f);
  mlp.pose_bias_ = random_matrix(pose_dim, 1, 0.1f).col(0);
  mlp.precompute();
  return mlp;
}

void ActiveMlp::precompute() {
  w1q_ = w1_.leftCols(query_dim_);
  w1p_ = w1_.rightCols(pose_dim_);
  u_ = w2_.transpose() * w1q_;
}

Eigen::VectorXf ActiveMlp::pose_embedding(const Eigen::Matrix4d& ego_to_image) const {
  Eigen::Matrix<float, 16, 1> vec;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) vec[i * 4 + j] = static_cast<float>(ego_to_image(i, j));
  }
  Eigen::VectorXf pe = pose_weight_ * vec + pose_bias_;
  const float norm = pe.norm();
  return 10.f * pe / std::max(norm, 1e-12f);
}

Eigen::MatrixXf ActiveMlp::query_terms(const Eigen::MatrixXf& queries) const {
  if (relu_) return w1q_ * queries;
  return u_ * queries;
}

Eigen::VectorXf ActiveMlp::camera_terms(const Eigen::VectorXf& pe) const {
  const Eigen::VectorXf hidden = w1p_ * pe + b1_;
  if (relu_) return hidden;
  Eigen::VectorXf scalar(1);
  scalar[0] = w2_.dot(hidden) + b2_;
  return scalar;
}

float ActiveMlp::pair_logit(const Eigen::MatrixXf& query_terms, Eigen::Index q, const Eigen::VectorXf& camera_terms) const {
  if (!relu_) return query_terms(0, q) + camera_terms[0];
  return w2_.dot((query_terms.col(q) + camera_terms).cwiseMax(0.f)) + b2_;
}

float ActiveMlp::naive_logit(const Eigen::VectorXf& query, const Eigen::VectorXf& pe) const {
  Eigen::VectorXf input(query_dim_ + pose_dim_);
  input << query, pe;
  Eigen::VectorXf hidden = w1_ * input + b1_;
  if (relu_) hidden = hidden.cwiseMax(0.f);
  return w2_.dot(hidden) + b2_;
}

}  // namespace actformer::selection
