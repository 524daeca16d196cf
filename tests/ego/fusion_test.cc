// PSA fusion on hand-made cases: the normaliser and occlusion under the
// summing rule, negative evidence, duplicates and range under the
// evidence-mean rule.

#include <gtest/gtest.h>

#include <Eigen/Core>

#include "common/geometry/pinhole_camera.h"
#include "ego/psa_fusion.h"
#include "common/features/feature_model.h"
#include "common/features/semantic_layout.h"
#include "ego/frame_outputs.h"
#include "ego/selection.h"
#include "tests/support/fake_vehicle.h"
#include "tests/support/wire_helpers.h"

namespace actformer::ego {
namespace {

using features::SemanticChannel;

// A sample that sees a car of objectness `o` centred at `center` (camera frame = ego frame here).
std::vector<float> car_sample(float o, const Eigen::Vector3f& center) {
  std::vector<float> s(features::kSemanticChannels, 0.f);
  s[features::kObjCar] = o;
  for (int k = 0; k < 3; ++k) s[features::kCenterX + k] = o * center[k] / features::kPositionScale;
  s[features::kHeadingX] = o;
  s[features::kLength] = o * 4.5f / features::kSizeScale;
  s[features::kWidth] = o * 1.9f / features::kSizeScale;
  s[features::kHeight] = o * 1.6f / features::kSizeScale;
  s[features::kBias] = 1.f;
  return s;
}

// A 4 x 4 grid of 25.6 m cells with one pillar point per cell.
geometry::BevGridSpec tiny_grid() {
  geometry::BevGridSpec grid;
  grid.rows = grid.cols = 4;
  grid.n_ref = 1;
  return grid;
}

// Car 1 has two cameras hitting the cell but only one kept (it sees the car);
// car 2 keeps one camera that sees nothing there. Normalised over kept cameras:
// car 1 adds 1/1 * I * 1 = 1 and car 2 adds 0, so objectness = 1. Over the hit
// set car 1 would add 1/2.
TEST(PsaFusion, NormalisesOverKeptCamerasOnly) {
  const geometry::BevGridSpec grid = tiny_grid();
  const uint32_t cell = 5;
  const Eigen::Vector3f center(float(grid.cell_center_x(1)), float(grid.cell_center_y(1)), 0.8f);
  PsaFusion fusion(grid, FusionOptions{.rule = FusionRule::kSum});
  fusion.add({1, geometry::Mat4::Identity(), {cell}, {1.f}, {1}, car_sample(1.f, center)});
  fusion.add({2, geometry::Mat4::Identity(), {cell}, {1.f}, {1}, std::vector<float>(features::kSemanticChannels, 0.f)});
  const auto counts = fusion.kept_counts();
  EXPECT_EQ(counts[1][cell], 1);
  EXPECT_EQ(counts[2][cell], 1);
  const auto fused = fusion.fuse();
  EXPECT_NEAR(fused[cell].objectness[0], 1.0f, 1e-6);
  EXPECT_NEAR(fused[cell].center.x(), center.x(), 1e-4);
  EXPECT_NEAR(fused[cell].size.x(), 4.5f, 1e-4);
  EXPECT_EQ(fused[0].weight, 0.f);
}

TEST(PsaFusion, TwoKeptCamerasOfOneCarShareItsWeight) {
  const geometry::BevGridSpec grid = tiny_grid();
  const uint32_t cell = 5;
  const Eigen::Vector3f center(float(grid.cell_center_x(1)), float(grid.cell_center_y(1)), 0.8f);
  PsaFusion fusion(grid, FusionOptions{.rule = FusionRule::kSum});
  fusion.add({1, geometry::Mat4::Identity(), {cell}, {1.f}, {1}, car_sample(1.f, center)});
  fusion.add({1, geometry::Mat4::Identity(), {cell}, {1.f}, {1}, car_sample(1.f, center)});
  fusion.add({2, geometry::Mat4::Identity(), {cell}, {1.f}, {1}, std::vector<float>(features::kSemanticChannels, 0.f)});
  // Car 1: 2 kept cameras of weight 1/2 each, both see it: 1; car 2: 0.
  EXPECT_NEAR(fusion.fuse()[cell].objectness[0], 1.0f, 1e-6);
  // I scales a camera's contribution: a third car keeping one camera at I = 0.5 that sees it adds 0.5.
  fusion.add({3, geometry::Mat4::Identity(), {cell}, {0.5f}, {1}, car_sample(1.f, center)});
  EXPECT_NEAR(fusion.fuse()[cell].objectness[0], 1.5f, 1e-6);
}

TEST(PsaFusion, OccludedSamplesDoNotCoverTheCell) {
  const geometry::BevGridSpec grid = tiny_grid();
  const uint32_t cell = 4 + 2;  // w = 2: x = 12.8 m ahead of a camera at the origin looking along +x
  const geometry::Mat4 ego_T_camera = geometry::camera_mount({0, 0, 0}, 0.0);
  const Eigen::Vector3f center(float(grid.cell_center_x(2)), float(grid.cell_center_y(1)), 0.8f);
  // The car's centre in that camera's frame (x right = -y, y down = -z, z forward = x).
  const Eigen::Vector3f center_cam(-center.y(), -center.z(), center.x());
  std::vector<float> occluded(features::kSemanticChannels, 0.f);
  occluded[features::kSurfaceDepth] = 5.f / features::kDepthScale;  // a wall 5 m away, the cell is 12.8 m away
  std::vector<float> open_ground = occluded;
  open_ground[features::kSurfaceDepth] = 40.f / features::kDepthScale;
  PsaFusion fusion(grid, FusionOptions{.rule = FusionRule::kSum});
  fusion.add({1, ego_T_camera, {cell}, {1.f}, {1}, car_sample(1.f, center_cam)});
  fusion.add({2, ego_T_camera, {cell}, {1.f}, {1}, occluded});
  EXPECT_NEAR(fusion.fuse()[cell].objectness[0], 1.f, 1e-5);
  EXPECT_NEAR(fusion.fuse()[cell].weight, 1.f, 1e-5) << "the occluded view does not cover the cell";
  fusion.add({3, ego_T_camera, {cell}, {1.f}, {1}, open_ground});
  EXPECT_NEAR(fusion.fuse()[cell].objectness[0], 1.f, 1e-5) << "a view that sees nothing adds nothing";
  EXPECT_NEAR(fusion.fuse()[cell].weight, 2.f, 1e-5) << "but it covers the cell";
}

TEST(PsaFusion, EvidenceFarFromTheCellIsGatedOut) {
  const geometry::BevGridSpec grid = tiny_grid();
  PsaFusion fusion(grid, FusionOptions{.rule = FusionRule::kSum, .attention_sigma_m = 2.0f});
  // The sample says the car is 20 m from the cell: attention ~ exp(-50).
  const Eigen::Vector3f far(float(grid.cell_center_x(1)) + 20, float(grid.cell_center_y(1)), 0.8f);
  fusion.add({1, geometry::Mat4::Identity(), {5}, {1.f}, {1}, car_sample(1.f, far)});
  EXPECT_LT(fusion.fuse()[5].objectness[0], 1e-6);
}

// The ego's own cameras through a network: maps of the own model's C
// channels (no embedding) must give the same semantic samples as the
// semantic maps they were served from.
TEST(OwnSamples, NetworkFeaturesAreDecodedWithTheOwnModel) {
  const features::FeatureModel model = *features::load_feature_model();
  const geometry::BevGridSpec grid = testing::grid_50();
  const geometry::Mat4 world_T_ego = geometry::Mat4::Identity();
  testing::FakeSensors sensors(0, world_T_ego, model);
  FrameState semantic;
  semantic.own = *sensors.capture({0, 0, false});
  for (const vehicle::CameraFeatures& cam : semantic.own.cameras) {
    semantic.own_selections.push_back(score_camera(grid, PartnerCamera{0, 0, cam.camera_id, cam.camera, world_T_ego}, world_T_ego, nullptr));
  }
  FrameState network = semantic;
  for (vehicle::CameraFeatures& cam : network.own.cameras) {
    sampling::FeatureMap served(model.channels(), cam.map.height, cam.map.width);
    for (int y = 0; y < cam.map.height; ++y) {
      for (int x = 0; x < cam.map.width; ++x) {
        Eigen::Map<Eigen::VectorXf>(served.pixel(x, y), model.channels()) =
            *model.embedding * Eigen::Map<const Eigen::VectorXf>(cam.map.pixel(x, y), features::kSemanticChannels);
      }
    }
    cam.map = std::move(served);
    cam.embedding = nullptr;
  }
  const std::vector<CameraSamples> want = own_samples(grid, semantic, model), got = own_samples(grid, network, model);
  ASSERT_FALSE(want.empty());
  ASSERT_EQ(got.size(), want.size()) << "network maps were skipped";
  for (std::size_t c = 0; c < want.size(); ++c) {
    ASSERT_EQ(got[c].semantic.size(), want[c].semantic.size());
    for (std::size_t i = 0; i < want[c].semantic.size(); ++i) ASSERT_NEAR(got[c].semantic[i], want[c].semantic[i], 1e-4) << c << " " << i;
  }
  // Maps of another channel count are not the own model's: skipped.
  for (vehicle::CameraFeatures& cam : network.own.cameras) cam.map = sampling::FeatureMap(32, cam.map.height, cam.map.width);
  EXPECT_TRUE(own_samples(grid, network, model).empty());
}

}  // namespace
}  // namespace actformer::ego

namespace actformer::ego {
namespace {

// The evidence-mean rule on hand cases: the ego sees a car at the cell;
// a partner camera that sees the cell empty lowers the score, a partner
// that also sees the car keeps it, and a duplicated partner does not
// double it.
class EvidenceMean : public ::testing::Test {
 protected:
  float objectness_with(const std::vector<std::pair<int, float>>& cars) const {
    PsaFusion fusion(grid_, FusionOptions{.rule = FusionRule::kEvidenceMean, .prior_weight = 0.25f, .confident_range_m = 0});
    for (const auto& [car, o] : cars) fusion.add({car, geometry::Mat4::Identity(), {kCell}, {1.f}, {1}, car_sample(o, center_)});
    return fusion.fuse()[kCell].objectness[0];
  }
  static constexpr uint32_t kCell = 5;
  const geometry::BevGridSpec grid_ = tiny_grid();
  const Eigen::Vector3f center_{float(grid_.cell_center_x(1)), float(grid_.cell_center_y(1)), 0.8f};
};

TEST_F(EvidenceMean, AViewThatSeesTheCellEmptyLowersItsScore) {
  const float alone = objectness_with({{0, 1.f}});
  EXPECT_NEAR(alone, 1.f / 1.25f, 1e-5);
  EXPECT_NEAR(objectness_with({{0, 1.f}, {1, 0.f}}), 1.f / 2.25f, 1e-5);
  EXPECT_LT(objectness_with({{0, 1.f}, {1, 0.f}}), alone);
  EXPECT_GT(objectness_with({{0, 1.f}, {1, 1.f}}), alone) << "agreement, less prior: a little higher";
}

TEST_F(EvidenceMean, ADuplicatedPartnerDoesNotDoubleADetection) {
  const float once = objectness_with({{0, 0.f}, {1, 1.f}});
  const float twice = objectness_with({{0, 0.f}, {1, 1.f}, {2, 1.f}});  // car 2: car 1's samples again
  EXPECT_LT(twice, 1.5f * once);
  EXPECT_LT(twice, 1.f) << "a mean of beliefs stays within them";
  PsaFusion sum(grid_, FusionOptions{.rule = FusionRule::kSum});  // the summing rule, for contrast: it does double
  sum.add({1, geometry::Mat4::Identity(), {kCell}, {1.f}, {1}, car_sample(1.f, center_)});
  sum.add({2, geometry::Mat4::Identity(), {kCell}, {1.f}, {1}, car_sample(1.f, center_)});
  EXPECT_NEAR(sum.fuse()[kCell].objectness[0], 2.f, 1e-5);
}

TEST_F(EvidenceMean, LowConfidenceViewsCountLess) {
  PsaFusion fusion(grid_, FusionOptions{.rule = FusionRule::kEvidenceMean, .prior_weight = 0.f, .confident_range_m = 0});
  fusion.add({0, geometry::Mat4::Identity(), {kCell}, {1.f}, {1}, car_sample(1.f, center_)});
  fusion.add({1, geometry::Mat4::Identity(), {kCell}, {0.25f}, {1}, car_sample(0.f, center_)});  // I = 0.25, sees nothing
  EXPECT_NEAR(fusion.fuse()[kCell].objectness[0], 1.f / 1.25f, 1e-5);
}

TEST_F(EvidenceMean, AFarViewWeighsLessThanANearOne) {
  // The ego sees the car; a partner camera sees the cell empty, from the
  // cell's own position (near) or from 60 m away (far).
  const auto score = [&](double partner_offset_m) {
    PsaFusion fusion(grid_, FusionOptions{.rule = FusionRule::kEvidenceMean, .prior_weight = 0.f, .confident_range_m = 25.f});
    geometry::Mat4 ego_T_partner = geometry::Mat4::Identity();
    ego_T_partner(0, 3) = grid_.cell_center_x(1) - partner_offset_m;
    ego_T_partner(1, 3) = grid_.cell_center_y(1);
    ego_T_partner(2, 3) = -1.0;  // the point lies ahead along +z: put the camera below it, looking up
    fusion.add({0, geometry::Mat4::Identity(), {kCell}, {1.f}, {1}, car_sample(1.f, center_)});
    fusion.add({1, ego_T_partner, {kCell}, {1.f}, {1}, car_sample(0.f, center_)});
    return fusion.fuse()[kCell].objectness[0];
  };
  EXPECT_LT(score(0.0), score(60.0)) << "the near empty view lowers the score more";
}

}  // namespace
}  // namespace actformer::ego
