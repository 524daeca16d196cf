#pragma once
// ActFormer's selection head as a libtorch module, in the reference form
// that common/selection/active_mlp.h evaluates (config/selector.proto):
//   PE(T) = 10 * normalize(pose_weight * vec(T) + pose_bias), T the 4x4
//   ego-to-image matrix of a camera (row-major vec);
//   logit = w2 . act(W1 [q; PE] + b1) + b2, act = ReLU or identity,
// with q the query (query + bev_pos, ego::query_features). W1 is one
// Linear(query_dim + pose_dim, hidden); the forward pass applies it split,
// W1q q once per cell and W1p PE + b1 once per camera, which is the same
// function (the concat product is the sum of the two).

#include <torch/torch.h>

#include "actformer/config/selector.pb.h"

namespace actformer::training {

struct SelectorNetImpl : torch::nn::Module {
  SelectorNetImpl(int query_dim, int pose_dim, int hidden_dim, bool relu);

  // Pair logits [P]: queries [cells, query_dim], cameras [n, 16] (vec of
  // ego-to-image), pair_cell / pair_camera int64 [P] indices into them.
  torch::Tensor forward(const torch::Tensor& queries, const torch::Tensor& cameras, const torch::Tensor& pair_cell,
                        const torch::Tensor& pair_camera);

  // The weights as the ego loads them (ActiveMlp::create).
  config::SelectorWeights to_weights() const;

  int query_dim, pose_dim, hidden_dim;
  bool relu;
  torch::nn::Linear pose{nullptr}, layer1{nullptr}, layer2{nullptr};
};
TORCH_MODULE(SelectorNet);

}  // namespace actformer::training
