// The projected codec's two fits (features/projection_fit.h), against
// oracles computed here with Eigen directly:
// - energy: P spans the top right singular vectors of the vectors (SVD);
// - decoded: on vectors whose energy lies mostly in channels the decoder
//   does not read, the energy fit loses what the ego decodes and the
//   decoded fit keeps it; its reported error equals the weighted error of
//   G^T P f against B^T f measured vector by vector, over the channels the
//   fusion reads.
// And a model carrying a projection decoder decodes with it, its digest
// covers it, and a bad one is refused by name.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/SVD>

#include "common/features/feature_model.h"
#include "common/features/projection_fit.h"
#include "common/features/semantic_layout.h"

namespace actformer::features {
namespace {

constexpr int kC = 32;
constexpr int kLatent = 4;  // the decoded vectors' rank
constexpr int kVectors = 2000;

Eigen::MatrixXf gaussian(int rows, int cols, unsigned seed, float scale = 1.f) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.f, scale);
  Eigen::MatrixXf m(rows, cols);
  for (int i = 0; i < m.size(); ++i) m(i) = n(rng);
  return m;
}

// Channels 0..15 carry a rank-4 signal the decoder reads (small); 16..31
// carry loud noise it ignores.
struct Case {
  Eigen::MatrixXf basis;    // C x 16
  Eigen::MatrixXf vectors;  // C x n
};

Case loud_unread_channels() {
  Case c;
  c.basis = Eigen::MatrixXf::Zero(kC, kSemanticChannels);
  c.basis.topRows(kSemanticChannels) = Eigen::MatrixXf::Identity(kSemanticChannels, kSemanticChannels);
  c.vectors.resize(kC, kVectors);
  c.vectors.topRows(kSemanticChannels) = gaussian(kSemanticChannels, kLatent, 1) * gaussian(kLatent, kVectors, 2, 0.1f);
  c.vectors.bottomRows(kC - kSemanticChannels) = gaussian(kC - kSemanticChannels, kVectors, 3, 10.f);
  return c;
}

// The decoded fit's error measured vector by vector: each semantic channel
// scaled to unit weighted RMS, each vector weighted by its objectness.
double decoded_error(const Case& c, const ProjectionFit::Fit& fit) {
  const Eigen::MatrixXd b = c.basis.cast<double>();
  Eigen::VectorXd weights(kVectors);
  for (int i = 0; i < kVectors; ++i) {
    const Eigen::VectorXd s = b.transpose() * c.vectors.col(i).cast<double>();
    double objectness = 0;
    for (int k = 0; k < kNumClasses; ++k) objectness += std::clamp(s(k), 0.0, 1.0);
    weights(i) = 1 + kObjectVectorWeight * std::min(objectness, 1.0);
  }
  Eigen::VectorXd rms = Eigen::VectorXd::Zero(kSemanticChannels);
  for (int i = 0; i < kVectors; ++i) rms += weights(i) * (b.transpose() * c.vectors.col(i).cast<double>()).cwiseAbs2();
  rms = (rms / weights.sum()).cwiseSqrt();
  for (int k = 0; k < kSemanticChannels; ++k) rms(k) /= kChannelImportance[k];  // an unimportant channel: infinite divisor, no error
  double error = 0, total = 0;
  const Eigen::MatrixXf g_float = fit.decoder.size() ? fit.decoder : Eigen::MatrixXf(fit.projection * c.basis);
  const Eigen::MatrixXd g = g_float.cast<double>();
  for (int i = 0; i < kVectors; ++i) {
    const Eigen::VectorXd f = c.vectors.col(i).cast<double>();
    const Eigen::VectorXd s = (b.transpose() * f).cwiseQuotient(rms);
    const Eigen::VectorXd decoded = (g.transpose() * (fit.projection.cast<double>() * f)).cwiseQuotient(rms);
    error += weights(i) * (decoded - s).squaredNorm();
    total += weights(i) * s.squaredNorm();
  }
  return error / total;
}

ProjectionFit::Fit fitted(ProjectionFit fit, const Case& c, int rank) {
  fit.add(c.vectors.data(), kVectors);
  return fit.fit(rank);
}

TEST(ProjectionFit, TheEnergyFitSpansTheTopSingularVectors) {
  const Case c = loud_unread_channels();
  const ProjectionFit::Fit fit = fitted(ProjectionFit::energy(kC), c, 6);
  const Eigen::JacobiSVD<Eigen::MatrixXf> svd(c.vectors, Eigen::ComputeThinU);
  const Eigen::MatrixXf u = svd.matrixU().leftCols(6);
  EXPECT_LT((fit.projection.transpose() * fit.projection - u * u.transpose()).cwiseAbs().maxCoeff(), 1e-3f);
  EXPECT_EQ(fit.decoder.size(), 0);
}

TEST(ProjectionFit, TheDecodedFitKeepsWhatTheDecoderReadsWhereTheEnergyFitLosesIt) {
  const Case c = loud_unread_channels();
  const ProjectionFit::Fit energy = fitted(ProjectionFit::energy(kC), c, kLatent);
  const ProjectionFit::Fit decoded = fitted(ProjectionFit::decoded(c.basis), c, kLatent);
  EXPECT_LT((decoded.projection * decoded.projection.transpose() - Eigen::MatrixXf::Identity(kLatent, kLatent)).cwiseAbs().maxCoeff(), 1e-4f);
  ASSERT_EQ(decoded.decoder.rows(), kLatent);
  ASSERT_EQ(decoded.decoder.cols(), kSemanticChannels);
  EXPECT_GT(decoded_error(c, energy), 0.9) << "the loud unread channels take every direction";
  EXPECT_LT(decoded_error(c, decoded), 1e-4) << "rank 4 holds a rank-4 decoded signal";
  EXPECT_NEAR(decoded.decoded_error, decoded_error(c, decoded), 1e-4);

  const ProjectionFit::Fit eight = fitted(ProjectionFit::decoded(c.basis), c, 8);
  EXPECT_TRUE(eight.decoder.allFinite()) << "directions beyond the decoded signal's rank carry nothing, and G stays finite";
  EXPECT_LT(decoded_error(c, eight), 1e-4);

  const ProjectionFit::Fit two = fitted(ProjectionFit::decoded(c.basis), c, 2);
  EXPECT_GT(two.decoded_error, 0.05) << "rank 2 cannot hold it";
  EXPECT_NEAR(two.decoded_error, decoded_error(c, two), 1e-4);
}

TEST(ProjectionFit, AModelWithAProjectionDecoderDecodesWithIt) {
  const Case c = loud_unread_channels();
  const ProjectionFit::Fit fit = fitted(ProjectionFit::decoded(c.basis), c, kLatent);
  config::FeatureModel config;
  config.set_name("learned_test");
  config.set_channels(kC);
  const Eigen::MatrixXf d = c.basis.transpose();
  for (Eigen::Index r = 0; r < d.rows(); ++r) {
    for (Eigen::Index col = 0; col < d.cols(); ++col) config.add_decoder(d(r, col));
  }
  set_projection(config, fit);
  auto model = make_feature_model(config, "test");
  ASSERT_TRUE(model.is_ok()) << model.status().message();
  ASSERT_TRUE(model->projected_basis);
  EXPECT_TRUE(model->projected_basis->isApprox(fit.decoder));

  config::FeatureModel changed = config;
  changed.set_projection_decoder(3, changed.projection_decoder(3) + 1e-3f);
  EXPECT_NE(make_feature_model(changed, "changed")->digest, model->digest);

  config::FeatureModel short_decoder = config;
  short_decoder.mutable_projection_decoder()->RemoveLast();
  auto refused = make_feature_model(short_decoder, "short");
  ASSERT_FALSE(refused.is_ok());
  EXPECT_NE(refused.status().message().find("projection_decoder: needs projection_rank x 16"), std::string::npos) << refused.status().message();

  config::FeatureModel no_projection = config;
  no_projection.clear_projection();
  no_projection.clear_projection_rank();
  refused = make_feature_model(no_projection, "bare");
  ASSERT_FALSE(refused.is_ok());
  EXPECT_NE(refused.status().message().find("projection_decoder: the model has no projection"), std::string::npos) << refused.status().message();

  config::FeatureModel nan = config;
  nan.set_projection_decoder(0, std::nanf(""));
  refused = make_feature_model(nan, "nan");
  ASSERT_FALSE(refused.is_ok());
  EXPECT_NE(refused.status().message().find("finite"), std::string::npos);
}

}  // namespace
}  // namespace actformer::features
