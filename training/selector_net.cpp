#include "training/selector_net.h"

namespace actformer::training {
namespace {

void copy_into(const torch::Tensor& t, google::protobuf::RepeatedField<float>* out) {
  const torch::Tensor flat = t.detach().contiguous().to(torch::kFloat32).reshape({-1});
  out->Add(flat.data_ptr<float>(), flat.data_ptr<float>() + flat.numel());
}

}  // namespace

SelectorNetImpl::SelectorNetImpl(int query_dim_, int pose_dim_, int hidden_dim_, bool relu_)
    : query_dim(query_dim_), pose_dim(pose_dim_), hidden_dim(hidden_dim_), relu(relu_) {
  pose = register_module("pose", torch::nn::Linear(16, pose_dim));
  layer1 = register_module("layer1", torch::nn::Linear(query_dim + pose_dim, hidden_dim));
  layer2 = register_module("layer2", torch::nn::Linear(hidden_dim, 1));
}

torch::Tensor SelectorNetImpl::forward(const torch::Tensor& queries, const torch::Tensor& cameras, const torch::Tensor& pair_cell,
                                       const torch::Tensor& pair_camera) {
  namespace F = torch::nn::functional;
  const torch::Tensor pe = 10.0 * F::normalize(pose->forward(cameras), F::NormalizeFuncOptions().p(2).dim(1).eps(1e-12));
  const torch::Tensor w1q = layer1->weight.slice(1, 0, query_dim);
  const torch::Tensor w1p = layer1->weight.slice(1, query_dim, query_dim + pose_dim);
  const torch::Tensor per_cell = torch::matmul(queries, w1q.t());                   // [cells, hidden]
  const torch::Tensor per_camera = torch::matmul(pe, w1p.t()) + layer1->bias;        // [n, hidden]
  torch::Tensor hidden = per_cell.index_select(0, pair_cell) + per_camera.index_select(0, pair_camera);
  if (relu) hidden = torch::relu(hidden);
  return layer2->forward(hidden).squeeze(1);
}

config::SelectorWeights SelectorNetImpl::to_weights() const {
  config::SelectorWeights w;
  w.set_query_dim(query_dim);
  w.set_pose_dim(pose_dim);
  w.set_hidden_dim(hidden_dim);
  w.set_relu(relu);
  copy_into(layer1->weight, w.mutable_w1());
  copy_into(layer1->bias, w.mutable_b1());
  copy_into(layer2->weight, w.mutable_w2());
  w.set_b2(layer2->bias.item<float>());
  copy_into(pose->weight, w.mutable_pose_weight());
  copy_into(pose->bias, w.mutable_pose_bias());
  return w;
}

}  // namespace actformer::training
