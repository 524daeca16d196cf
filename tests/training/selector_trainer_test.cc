// The libtorch trainer: the weights it exports compute the network's own
// logits in the ego's evaluator (ActiveMlp), it lowers the loss on a tiny
// set of simulated frames, and the same seed gives the same weights bit for
// bit (what makes the shipped weights reproducible) while another seed
// does not.

#include <gtest/gtest.h>

#include <random>

#include "common/features/feature_model.h"
#include "common/selection/active_mlp.h"
#include "tests/support/tiny_frame_spec.h"
#include "training/selector_net.h"
#include "training/selector_trainer.h"

namespace actformer::training {
namespace {

void expect_export_matches(bool relu) {
  torch::manual_seed(3);
  SelectorNet net(256, 256, 32, relu);
  auto mlp = selection::ActiveMlp::create(net->to_weights());
  ASSERT_TRUE(mlp.is_ok()) << mlp.status().message();
  const torch::Tensor queries = torch::randn({7, 256});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-40, 40);
  std::vector<Eigen::Matrix4d> matrices(3);
  torch::Tensor cameras = torch::empty({3, 16});
  for (int c = 0; c < 3; ++c) {
    matrices[c] = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 12; ++i) matrices[c](i / 4, i % 4) = u(rng) * (i % 4 == 3 ? 10 : 1);
    for (int i = 0; i < 16; ++i) cameras[c][i] = static_cast<float>(matrices[c](i / 4, i % 4));
  }
  const torch::Tensor cell = torch::tensor({0, 3, 6, 2, 5}, torch::kInt64), camera = torch::tensor({0, 1, 2, 2, 0}, torch::kInt64);
  const torch::Tensor logits = net->forward(queries, cameras, cell, camera);
  const Eigen::MatrixXf q = Eigen::Map<const Eigen::Matrix<float, 256, 7>>(queries.contiguous().data_ptr<float>());
  for (int p = 0; p < 5; ++p) {
    const Eigen::VectorXf pe = mlp->pose_embedding(matrices[camera[p].item<int64_t>()]);
    const float expected = mlp->naive_logit(q.col(cell[p].item<int64_t>()), pe);
    EXPECT_NEAR(logits[p].item<float>(), expected, 1e-4f * (1 + std::abs(expected))) << "pair " << p << (relu ? " relu" : " linear");
  }
}

TEST(SelectorTrainer, ExportedWeightsComputeTheNetworksLogits) {
  expect_export_matches(true);
  expect_export_matches(false);
}

std::vector<TrainingFrame> tiny_set() {
  auto model = features::load_feature_model("");
  auto frames = make_training_frames(testing::tiny_frame_spec(3, 2), *model, config::BACKBONE_SIM);
  EXPECT_TRUE(frames.is_ok()) << frames.status().message();
  return frames.is_ok() ? *frames : std::vector<TrainingFrame>{};
}

TrainOptions small_options() {
  TrainOptions o;
  o.hidden_dim = 16;
  o.pose_dim = 32;
  o.pos_weight = 10;
  return o;
}

TEST(SelectorTrainer, LowersTheLossOnATinySet) {
  const std::vector<TrainingFrame> frames = tiny_set();
  ASSERT_EQ(frames.size(), 4u);
  TrainOptions o = small_options();
  o.epochs = 25;
  const TrainResult result = train_selector(frames, frames, o);
  ASSERT_EQ(result.curve.size(), 26u);
  EXPECT_LT(result.curve.back().train_loss, 0.5 * result.curve.front().train_loss);
  EXPECT_LT(result.curve.back().heldout_loss, 0.5 * result.curve.front().heldout_loss);
  EXPECT_GT(result.positive_fraction, 0);
  EXPECT_TRUE(result.weights.has_eps());
  EXPECT_TRUE(selection::ActiveMlp::create(result.weights).is_ok());
}

TEST(SelectorTrainer, TheSameSeedGivesTheSameWeightsAndAnotherSeedOthers) {
  const std::vector<TrainingFrame> frames = tiny_set();
  TrainOptions o = small_options();
  o.epochs = 2;
  const std::string first = train_selector(frames, {}, o).weights.SerializeAsString();
  EXPECT_EQ(train_selector(frames, {}, o).weights.SerializeAsString(), first);
  o.seed = 2;
  EXPECT_NE(train_selector(frames, {}, o).weights.SerializeAsString(), first);
}

}  // namespace
}  // namespace actformer::training
