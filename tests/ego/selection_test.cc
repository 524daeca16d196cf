// Selection: the split MLP equals the naive concat MLP; N_ori and N_act
// from frustum-rasterized, split evaluation equal a brute-force count; the
// ego's cached query terms equal the terms of the reference-form queries.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/geometry/hit_set.h"
#include "ego/selection.h"
#include "tests/support/random_rig.h"

namespace actformer::ego {
namespace {

TEST(ActiveMlp, SplitEqualsNaiveConcat) {
  for (bool relu : {false, true}) {
    const auto mlp = selection::ActiveMlp::random(64, 48, 32, relu, relu ? 5 : 6);
    std::mt19937_64 rng(7);
    std::normal_distribution<float> normal(0.f, 1.f);
    Eigen::MatrixXf queries(64, 40);
    for (Eigen::Index i = 0; i < queries.size(); ++i) queries.data()[i] = normal(rng);
    const Eigen::MatrixXf terms = mlp.query_terms(queries);
    for (int cam = 0; cam < 10; ++cam) {
      Eigen::Matrix4d t = Eigen::Matrix4d::Random() * 100;
      const Eigen::VectorXf pe = mlp.pose_embedding(t);
      EXPECT_NEAR(pe.norm(), 10.f, 1e-4);
      const Eigen::VectorXf camera_terms = mlp.camera_terms(pe);
      EXPECT_EQ(camera_terms.size(), relu ? 32 : 1);
      for (Eigen::Index q = 0; q < queries.cols(); ++q) {
        ASSERT_NEAR(mlp.pair_logit(terms, q, camera_terms), mlp.naive_logit(queries.col(q), pe), 1e-5)
            << (relu ? "relu" : "linear") << " q " << q;
      }
    }
  }
}

TEST(ActiveMlp, WeightsAreValidated) {
  config::SelectorWeights w;
  w.set_query_dim(4);
  w.set_pose_dim(4);
  w.set_hidden_dim(2);
  for (int i = 0; i < 15; ++i) w.add_w1(0.1f);  // needs 16
  auto mlp = selection::ActiveMlp::create(w);
  ASSERT_FALSE(mlp.is_ok());
  EXPECT_NE(mlp.status().message().find("w1 needs 16"), std::string::npos) << mlp.status().message();
}

TEST(ActiveMlp, LogitThresholdMatchesSigmoid) {
  const float t = selection::logit_threshold(0.01);
  EXPECT_NEAR(1.0 / (1.0 + std::exp(-t)), 0.01, 1e-7);
}

// Counts over random rigs: the protocol path (frustum hits, split MLP,
// logit threshold) against brute force (every cell tested, naive MLP).
TEST(ActiveMlp, WeightsWithAnEpsOutsideZeroOneAreRefusedByName) {
  config::SelectorWeights w;
  w.set_query_dim(2);
  w.set_pose_dim(2);
  w.set_hidden_dim(1);
  for (int i = 0; i < 4; ++i) w.add_w1(0.1f);
  w.add_b1(0);
  w.add_w2(1);
  for (int i = 0; i < 32; ++i) w.add_pose_weight(0.1f);
  for (int i = 0; i < 2; ++i) w.add_pose_bias(0);
  ASSERT_TRUE(selection::ActiveMlp::create(w).is_ok());
  for (double eps : {0.0, 1.0, -0.5, std::nan("")}) {
    w.set_eps(eps);
    const auto mlp = selection::ActiveMlp::create(w);
    ASSERT_FALSE(mlp.is_ok()) << eps;
    EXPECT_NE(mlp.status().message().find("eps"), std::string::npos) << mlp.status().message();
  }
  w.set_eps(0.08);
  EXPECT_TRUE(selection::ActiveMlp::create(w).is_ok());
}

TEST(ActiveMlp, CachedQueryTermsEqualTheTermsOfTheQueryFeatures) {
  geometry::BevGridSpec grid;
  grid.rows = 12;
  grid.cols = 9;
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::vector<FusedCell> own(grid.num_cells());
  for (FusedCell& c : own) {
    for (float& o : c.objectness) o = std::abs(u(rng));
    c.center = {30 * u(rng), 30 * u(rng)};
    c.heading = {u(rng), u(rng)};
    c.size = {4 + u(rng), 2 + u(rng), 1.5f};
    c.weight = std::abs(u(rng));
  }
  Eigen::MatrixXf embedding(64, features::kSemanticChannels);
  for (Eigen::Index i = 0; i < embedding.size(); ++i) embedding.data()[i] = u(rng);
  for (bool relu : {false, true}) {
    const auto mlp = selection::ActiveMlp::random(64, 48, 16, relu, 22);
    const Eigen::MatrixXf reference = mlp.query_terms(query_features(grid, own, embedding));
    const Eigen::MatrixXf cached = QueryTermCache(mlp, grid, embedding).terms(own);
    ASSERT_EQ(cached.rows(), reference.rows());
    ASSERT_EQ(cached.cols(), grid.num_cells());
    EXPECT_LT((cached - reference).cwiseAbs().maxCoeff(), 1e-4f * (1 + reference.cwiseAbs().maxCoeff())) << (relu ? "relu" : "linear");
  }
}

TEST(Selection, CountsEqualBruteForce) {
  const auto mlp = selection::ActiveMlp::random(32, 32, 16, true, 11);
  const double eps = 0.3;
  std::mt19937_64 rng(12);
  std::normal_distribution<float> normal(0.f, 1.f);
  geometry::BevGridSpec grid;
  grid.rows = grid.cols = 60;
  Eigen::MatrixXf queries(32, grid.num_cells());
  for (Eigen::Index i = 0; i < queries.size(); ++i) queries.data()[i] = normal(rng);
  const MlpSelector selector(mlp, queries, eps);
  const float threshold = selection::logit_threshold(eps);
  std::size_t n_ori = 0, n_act = 0, brute_ori = 0, brute_act = 0, borderline = 0;
  for (int r = 0; r < 40; ++r) {
    const testing::RandomRig rig = testing::make_random_rig(rng);
    const PartnerCamera camera{1, 1, 0, rig.camera, rig.world_T_vehicle};
    CameraSelection sel = score_camera(grid, camera, rig.world_T_ego, &selector, VehicleFootprint{0, 0});  // R_hit itself
    apply_threshold(sel, eps);
    n_ori += sel.hits.cells.size();
    n_act += sel.kept_cells.size();
    auto projector = geometry::CameraProjector::create(rig.camera, rig.world_T_vehicle, rig.world_T_ego);
    const Eigen::VectorXf pe = mlp.pose_embedding(ego_to_image(*projector));
    const auto brute = geometry::compute_camera_hits_brute_force(grid, *projector);
    for (uint32_t cell : brute->cells) {
      ++brute_ori;
      const float logit = mlp.naive_logit(queries.col(cell), pe);
      brute_act += logit > threshold;
      borderline += std::abs(logit - threshold) < 1e-4f;
    }
  }
  EXPECT_GT(n_ori, 1000u);
  EXPECT_EQ(n_ori, brute_ori);
  EXPECT_EQ(borderline, 0u) << "a pair this close to the threshold could legitimately differ";
  EXPECT_EQ(n_act, brute_act);
  EXPECT_GT(n_act, 0u);
  EXPECT_LT(n_act, n_ori);
}

TEST(Selection, PriorInterestFallsStrictlyOverAllOfItsRange) {
  double previous = 2;
  for (double d = 0.5; d < 2000; d *= 1.1) {
    const double interest = prior_interest(d, 80);
    ASSERT_LT(interest, previous) << d;
    ASSERT_GT(interest, 0) << d;
    previous = interest;
  }
  EXPECT_NEAR(prior_interest(76 - 1e-9, 80), prior_interest(76 + 1e-9, 80), 1e-9) << "continuous at the knee";
}

TEST(Selection, NActFallsStrictlyOverAnEpsSweepOfThePrior) {
  // One fixed frame: a partner camera 60 m ahead of the ego looking back
  // over a 100 x 100 m grid, nothing seen well by the ego; max range 40 m
  // puts cells on both sides of the prior's knee.
  geometry::BevGridSpec grid;
  grid.rows = grid.cols = 100;
  const GeometricPrior prior(grid, std::vector<uint8_t>(grid.num_cells(), 0), 40.0);
  geometry::PinholeCamera cam;
  cam.width = 800;
  cam.height = 450;
  cam.fx = cam.fy = 300;
  cam.cx = 400;
  cam.cy = 225;
  cam.vehicle_T_camera = geometry::camera_mount({0, 0, 1.6}, 3.14159265358979);
  const PartnerCamera camera{1, 1, 0, cam, geometry::make_transform({60, 0, 0}, 0.0)};
  CameraSelection sel = score_camera(grid, camera, geometry::Mat4::Identity(), &prior, VehicleFootprint{});
  ASSERT_GT(sel.hits.cells.size(), 2000u);
  std::size_t previous = sel.hits.cells.size() + 1;
  for (double eps : {0.001, 0.02, 0.03, 0.04, 0.045, 0.1, 0.3, 0.5, 0.7}) {
    apply_threshold(sel, eps);
    EXPECT_LT(sel.kept_cells.size(), previous) << "eps " << eps << " keeps as many pairs as the eps before it";
    EXPECT_GT(sel.kept_cells.size(), 0u) << eps;
    previous = sel.kept_cells.size();
  }
}

TEST(Selection, APairScoringExactlyEpsIsNotKept) {
  // The paper keeps I > eps, not I >= eps.
  CameraSelection sel;
  sel.hits.cells = {3, 5, 8};
  sel.hits.ref_valid = {1, 1, 1};
  sel.scores = {0.5f, 0.25f, 0.75f};
  apply_threshold(sel, 0.25);
  EXPECT_EQ(sel.kept_cells, (std::vector<uint32_t>{3, 8}));
}

TEST(Selection, KeepBestPerCellLimitsCameras) {
  std::vector<CameraSelection> sels(3);
  for (int s = 0; s < 3; ++s) {
    sels[s].hits.cells = {4, 9};
    sels[s].hits.ref_valid = {1, 1};
    sels[s].scores = {0.1f * (s + 1), 0.5f};
  }
  keep_best_per_cell(sels, 2, 10);
  EXPECT_EQ(sels[0].scores[0], 0.f);  // cell 4: cameras 2 and 1 are better
  EXPECT_GT(sels[1].scores[0], 0.f);
  EXPECT_GT(sels[2].scores[0], 0.f);
  EXPECT_GT(sels[0].scores[1], 0.f);  // cell 9: a tie keeps the earlier cameras
  EXPECT_GT(sels[1].scores[1], 0.f);
  EXPECT_EQ(sels[2].scores[1], 0.f);
}

}  // namespace
}  // namespace actformer::ego
