// The feature model's two kinds. A simulated model decodes with its
// embedding (basis = E, and P E for the projected codec), exactly as
// before learned decoders existed. A learned model decodes with its decoder:
// semantic = D f, and for the projected codec's k values y = P f,
// semantic = D P^T y (checked against a direct Eigen computation, the
// oracle). A model may not carry both, and a decoder of the wrong size or
// with non-finite values is refused by name.

#include <gtest/gtest.h>

#include <cmath>

#include "common/features/feature_model.h"
#include "common/features/projection_fit.h"
#include "common/features/semantic_layout.h"

namespace actformer::features {
namespace {

constexpr int kC = 24;

Eigen::MatrixXf seeded_matrix(int rows, int cols, unsigned seed) {
  std::srand(seed);
  return Eigen::MatrixXf::Random(rows, cols);
}

config::FeatureModel learned_config(const Eigen::MatrixXf& decoder) {
  config::FeatureModel config;
  config.set_name("learned_test");
  config.set_channels(static_cast<int>(decoder.cols()));
  for (Eigen::Index r = 0; r < decoder.rows(); ++r) {
    for (Eigen::Index c = 0; c < decoder.cols(); ++c) config.add_decoder(decoder(r, c));
  }
  return config;
}

TEST(FeatureModel, TheSimulatedModelDecodesWithItsEmbedding) {
  auto model = load_feature_model();
  ASSERT_TRUE(model.is_ok());
  EXPECT_FALSE(model->learned());
  ASSERT_TRUE(model->embedding && model->basis);
  EXPECT_EQ(model->basis.get(), model->embedding.get());
  EXPECT_EQ(model->channels(), 256);
  EXPECT_TRUE(model->embedding->isApprox(generated_embedding(256, 7)));
  const Eigen::MatrixXf e = *model->embedding;
  EXPECT_LT((e.transpose() * e - Eigen::MatrixXf::Identity(16, 16)).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(FeatureModel, ALearnedModelDecodesWithItsDecoder) {
  const Eigen::MatrixXf d = seeded_matrix(kSemanticChannels, kC, 1);
  auto model = make_feature_model(learned_config(d), "test");
  ASSERT_TRUE(model.is_ok()) << model.status().message();
  EXPECT_TRUE(model->learned());
  EXPECT_EQ(model->embedding, nullptr);
  const Eigen::VectorXf f = seeded_matrix(kC, 1, 2);
  const Eigen::VectorXf semantic = model->basis->transpose() * f;
  EXPECT_LT((semantic - d * f).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(FeatureModel, ALearnedModelsProjectedCodecDecodesThroughTheProjection) {
  const Eigen::MatrixXf d = seeded_matrix(kSemanticChannels, kC, 3);
  ProjectionFit fit = ProjectionFit::energy(kC);
  const Eigen::MatrixXf vectors = seeded_matrix(kC, 200, 4);
  fit.add(vectors.data(), 200);
  const ProjectionFit::Fit fitted = fit.fit(6);
  const Eigen::MatrixXf p = fitted.projection;  // 6 x C, orthonormal rows
  EXPECT_LT((p * p.transpose() - Eigen::MatrixXf::Identity(6, 6)).cwiseAbs().maxCoeff(), 1e-4f);
  config::FeatureModel config = learned_config(d);
  set_projection(config, fitted);
  auto model = make_feature_model(config, "test");
  ASSERT_TRUE(model.is_ok()) << model.status().message();
  ASSERT_TRUE(model->projected_basis);
  EXPECT_EQ(model->projected_embedding, nullptr) << "nothing to embed: the network serves its own channels";
  const Eigen::VectorXf f = seeded_matrix(kC, 1, 5);
  const Eigen::VectorXf y = p * f;  // what an agent sends
  const Eigen::VectorXf semantic = model->projected_basis->transpose() * y;
  EXPECT_LT((semantic - d * p.transpose() * y).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(FeatureModel, TheDigestCoversTheDecoder) {
  Eigen::MatrixXf d = seeded_matrix(kSemanticChannels, kC, 6);
  const uint64_t a = make_feature_model(learned_config(d), "a")->digest;
  d(3, 7) += 1e-3f;
  const uint64_t b = make_feature_model(learned_config(d), "b")->digest;
  EXPECT_NE(a, b);
  EXPECT_NE(a, load_feature_model()->digest);
}

TEST(FeatureModel, BadDecodersAreRefusedByName) {
  const Eigen::MatrixXf d = seeded_matrix(kSemanticChannels, kC, 7);
  config::FeatureModel short_decoder = learned_config(d);
  short_decoder.mutable_decoder()->RemoveLast();
  auto refused = make_feature_model(short_decoder, "short");
  ASSERT_FALSE(refused.is_ok());
  EXPECT_NE(refused.status().message().find("decoder: needs 16 x channels"), std::string::npos) << refused.status().message();

  config::FeatureModel both = learned_config(d);
  both.add_embedding(1.f);
  refused = make_feature_model(both, "both");
  ASSERT_FALSE(refused.is_ok());
  EXPECT_NE(refused.status().message().find("an embedding or a decoder, not both"), std::string::npos);

  config::FeatureModel nan = learned_config(d);
  nan.set_decoder(5, std::nanf(""));
  refused = make_feature_model(nan, "nan");
  ASSERT_FALSE(refused.is_ok());
  EXPECT_NE(refused.status().message().find("finite"), std::string::npos);

  config::FeatureModel narrow_simulated;
  narrow_simulated.set_channels(8);
  refused = make_feature_model(narrow_simulated, "narrow");
  ASSERT_FALSE(refused.is_ok());
  EXPECT_NE(refused.status().message().find("at least 16"), std::string::npos);
}

}  // namespace
}  // namespace actformer::features
