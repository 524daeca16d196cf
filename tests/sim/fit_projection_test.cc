// actformer_fit_projection: the model it writes loads, its projection keeps
// the simulated features' 16-dimensional span at rank 16 (P^T P E = E) and
// not at rank 4, and the same flags write the same file; a rank above the
// default model's channels is refused.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "common/features/feature_model.h"
#include "common/process/child_process.h"

namespace actformer {
namespace {

std::string fit(int rank, const std::string& name) {
  const std::string out = ::testing::TempDir() + "/" + name + ".pbtxt";
  auto child = process::ChildProcess::spawn({ACTFORMER_FIT_PROJECTION, "--backbone", "sim", "--rank", std::to_string(rank), "--frames", "1",
                                             "--pixel-step", "40", "--out", out},
                                            ::testing::TempDir() + "/" + name + ".log");
  EXPECT_TRUE(child.is_ok());
  EXPECT_EQ(child->wait_for(std::chrono::seconds(120)), 0);
  return out;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(FitProjection, RankSixteenSpansTheSimulatedFeaturesAndIsReproducible) {
  const std::string path = fit(16, "fit16");
  auto model = features::load_feature_model(path);
  ASSERT_TRUE(model.is_ok()) << model.status().message();
  ASSERT_EQ(model->projection_rank(), 16);
  const Eigen::MatrixXf& p = *model->projection;
  const Eigen::MatrixXf& e = *model->embedding;
  EXPECT_LT((p.transpose() * (p * e) - e).cwiseAbs().maxCoeff(), 1e-3f) << "the span of the embedding is kept";
  EXPECT_EQ(model->name(), "simulated+pca16");
  EXPECT_EQ(slurp(fit(16, "fit16_again")), slurp(path)) << "the same flags write the same model";

  auto low = features::load_feature_model(fit(4, "fit4"));
  ASSERT_TRUE(low.is_ok());
  const Eigen::MatrixXf& q = *low->projection;
  EXPECT_GT((q.transpose() * (q * e) - e).cwiseAbs().maxCoeff(), 0.1f) << "rank 4 cannot hold 16 dimensions";
}

TEST(FitProjection, ARankAboveTheChannelsIsRefused) {
  auto child = process::ChildProcess::spawn({ACTFORMER_FIT_PROJECTION, "--rank", "300", "--out", ::testing::TempDir() + "/x.pbtxt"},
                                            ::testing::TempDir() + "/fit300.log");
  ASSERT_TRUE(child.is_ok());
  EXPECT_EQ(child->wait_for(std::chrono::seconds(30)), 2);
}

}  // namespace
}  // namespace actformer
