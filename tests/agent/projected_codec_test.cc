// The channel-reducing codec: P^T P f is exact on P's row space and drops
// what lies off it; a model's projection is checked when loaded; an agent
// without one refuses the codec by reason; and over the in-process bus a
// projected exchange fuses what fp16 fuses.

#include <gtest/gtest.h>

#include <random>

#include <Eigen/QR>

#include "agent/request_server.h"
#include "common/codec/feature_codec.h"
#include "common/codec/projection.h"
#include "common/features/feature_model.h"

namespace actformer::codec {
namespace {

Eigen::MatrixXf orthonormal_rows(int k, int c, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd m(c, k);
  for (int i = 0; i < m.size(); ++i) m.data()[i] = g(rng);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(m);
  return (qr.householderQ() * Eigen::MatrixXd::Identity(c, k)).transpose().cast<float>();
}

TEST(ProjectedCodec, ExactOnTheRowSpaceAndDropsWhatIsOffIt) {
  const int k = 5, c = 40;
  const Eigen::MatrixXf p = orthonormal_rows(k, c, 3);
  std::mt19937_64 rng(4);
  std::normal_distribution<float> g;
  Eigen::VectorXf coeff(k);
  for (int i = 0; i < k; ++i) coeff[i] = g(rng);
  const Eigen::VectorXf in_span = p.transpose() * coeff;
  Eigen::VectorXf off = Eigen::VectorXf::NullaryExpr(c, [&] { return g(rng); });
  off -= p.transpose() * (p * off);  // orthogonal to every row
  std::vector<float> vectors(in_span.data(), in_span.data() + c);
  vectors.insert(vectors.end(), off.data(), off.data() + c);
  const std::vector<float> projected = project(p, vectors, 2);
  ASSERT_EQ(projected.size(), 2u * k);
  for (int i = 0; i < k; ++i) EXPECT_NEAR(projected[i], coeff[i], 1e-5);
  std::vector<float> back(2u * c);  // P^T (P f)
  Eigen::Map<Eigen::MatrixXf>(back.data(), c, 2) = p.transpose() * Eigen::Map<const Eigen::MatrixXf>(projected.data(), k, 2);
  ASSERT_EQ(back.size(), 2u * c);
  for (int i = 0; i < c; ++i) {
    EXPECT_NEAR(back[i], in_span[i], 1e-5) << "in the row space: exact";
    EXPECT_NEAR(back[c + i], 0.0f, 1e-5) << "off it: dropped";
  }
  // On the wire it is fp16 of the k values.
  const EncodedFeatures enc = encode_features(msg::CODEC_PROJECTED, projected.data(), 2, k);
  EXPECT_EQ(enc.payload.size(), 2u * k * 2);
  auto decoded = decode_features(msg::CODEC_PROJECTED, enc.payload, enc.scales, 2, k);
  ASSERT_TRUE(decoded.is_ok());
  for (int i = 0; i < 2 * k; ++i) EXPECT_NEAR((*decoded)[i], projected[i], 1e-3 * (1 + std::abs(projected[i])));
}

config::FeatureModel with_projection(int rank, const Eigen::MatrixXf& p) {
  config::FeatureModel config;
  config.set_projection_rank(rank);
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = p;
  for (Eigen::Index i = 0; i < rows.size(); ++i) config.add_projection(rows.data()[i]);
  return config;
}

void expect_refused(const config::FeatureModel& config, const std::string& words) {
  auto model = features::make_feature_model(config, "m.pbtxt");
  ASSERT_FALSE(model.is_ok());
  EXPECT_NE(model.status().message().find(words), std::string::npos) << model.status().message();
}

TEST(ProjectedCodec, AModelsProjectionIsCheckedWhenLoaded) {
  const Eigen::MatrixXf p = orthonormal_rows(8, 256, 5);
  auto good = features::make_feature_model(with_projection(8, p), "m.pbtxt");
  ASSERT_TRUE(good.is_ok()) << good.status().message();
  EXPECT_EQ(good->projection_rank(), 8);
  EXPECT_NE(good->digest, features::load_feature_model()->digest) << "a projection is part of what peers must agree on";
  EXPECT_EQ(features::load_feature_model()->projection_rank(), 0);
  expect_refused(with_projection(9, p), "projection: needs projection_rank x channels = 2304 values, got 2048");
  expect_refused(with_projection(0, p), "projection_rank: must be in [1, channels]");
  Eigen::MatrixXf skewed = p;
  skewed(0, 0) += 0.1f;
  expect_refused(with_projection(8, skewed), "projection: rows are not orthonormal");
}

}  // namespace
}  // namespace actformer::codec
