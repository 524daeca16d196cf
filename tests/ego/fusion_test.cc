// PSA fusion on hand-made cases: the normaliser, occlusion and axial
// headings under the summing rule, negative evidence, duplicates and range
// under the evidence-mean rule.

#include <gtest/gtest.h>

#include <Eigen/Core>

#include "common/geometry/pinhole_camera.h"
#include "ego/psa_fusion.h"
#include "common/features/feature_model.h"
#include "common/features/object_frame.h"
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
// Two views of one car whose headings (axes, from a ray-frame model) point
// opposite ways: aligned, they average to the car's axis; as directions
// they would cancel.
TEST(PsaFusion, AxialHeadingsAreAlignedBeforeTheyAverage) {
  const geometry::BevGridSpec grid = tiny_grid();
  const uint32_t cell = 5;
  const Eigen::Vector3f center(float(grid.cell_center_x(1)), float(grid.cell_center_y(1)), 0.8f);
  std::vector<float> forward = car_sample(1.f, center), backward = forward;
  forward[features::kHeadingX] = 0.8f;
  forward[features::kHeadingY] = 0.6f;
  backward[features::kHeadingX] = -0.8f;
  backward[features::kHeadingY] = -0.6f;
  for (const bool axial : {true, false}) {
    PsaFusion fusion(grid, FusionOptions{.rule = FusionRule::kSum});
    CameraSamples a{1, geometry::Mat4::Identity(), {cell}, {1.f}, {1}, forward};
    CameraSamples b{2, geometry::Mat4::Identity(), {cell}, {1.f}, {1}, backward};
    a.axial_heading = b.axial_heading = axial;
    fusion.add(a);
    fusion.add(b);
    const Eigen::Vector2f heading = fusion.fuse()[cell].heading;
    if (axial) {
      EXPECT_NEAR(std::abs(heading.normalized().dot(Eigen::Vector2f(0.8f, 0.6f))), 1.f, 1e-5);
      EXPECT_GT(heading.norm(), 0.5f);
    } else {
      EXPECT_LT(heading.norm(), 1e-5f) << "directions cancel: the test would not see a missing alignment";
    }
  }
}

// The ego's own frame from fake sensors at the world origin, each camera scored on `grid`.
FrameState own_frame(const geometry::BevGridSpec& grid, const features::FeatureModel& model) {
  const geometry::Mat4 world_T_ego = geometry::Mat4::Identity();
  testing::FakeSensors sensors(0, world_T_ego, model);
  FrameState frame;
  frame.own = *sensors.capture({0, 0, false});
  for (const vehicle::CameraFeatures& cam : frame.own.cameras) {
    frame.own_selections.push_back(score_camera(grid, PartnerCamera{0, 0, cam.camera_id, cam.camera, world_T_ego}, world_T_ego, nullptr, VehicleFootprint{}));
  }
  return frame;
}

TEST(OwnSamples, NetworkFeaturesAreDecodedWithTheOwnModel) {
  const features::FeatureModel model = *features::load_feature_model();
  const geometry::BevGridSpec grid = testing::grid_50();
  FrameState semantic = own_frame(grid, model);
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

// A learned model whose attributes are in the ray frame (decoder [I | 0],
// 17 channels): its maps hold the simulated semantic vectors turned into
// each feature pixel's ray frame. The ego's own samples come back in the
// camera frame, as the simulated maps give them; the headings as axes.
TEST(OwnSamples, ARayFrameModelsSamplesComeBackInTheCameraFrame) {
  const features::FeatureModel simulated = *features::load_feature_model();
  const geometry::BevGridSpec grid = testing::grid_50();
  FrameState semantic = own_frame(grid, simulated);
  for (vehicle::CameraFeatures& cam : semantic.own.cameras) {
    // Every pixel sees one car, 2 m right of and 20 m ahead of the camera (its attributes do not change from pixel to pixel).
    for (int y = 0; y < cam.map.height; ++y) {
      for (int x = 0; x < cam.map.width; ++x) {
        float* s = cam.map.pixel(x, y);
        const std::vector<float> car = car_sample(0.8f, {2.f, 0.5f, 20.f});
        std::copy(car.begin(), car.end(), s);
        s[features::kHeadingX] = 0.8f * 0.6f;
        s[features::kHeadingZ] = 0.8f * 0.8f;
      }
    }
  }
  constexpr int kC = features::kSemanticChannels + 1;
  config::FeatureModel ray_config;
  ray_config.set_name("ray_identity");
  ray_config.set_channels(kC);
  ray_config.set_object_frame(config::OBJECT_FRAME_RAY);
  for (int r = 0; r < features::kSemanticChannels; ++r) {
    for (int c = 0; c < kC; ++c) ray_config.add_decoder(r == c ? 1.f : 0.f);
  }
  const features::FeatureModel ray_model = *features::make_feature_model(ray_config, "test");
  FrameState network = semantic;
  for (vehicle::CameraFeatures& cam : network.own.cameras) {
    sampling::FeatureMap served(kC, cam.map.height, cam.map.width);
    for (int y = 0; y < cam.map.height; ++y) {
      for (int x = 0; x < cam.map.width; ++x) {
        float* out = served.pixel(x, y);
        std::copy_n(cam.map.pixel(x, y), features::kSemanticChannels, out);
        out[kC - 1] = 0.f;
        const Eigen::Vector2d ray = features::ray_of(cam.camera, {(x + 0.5) * cam.stride, (y + 0.5) * cam.stride});
        features::camera_to_ray_frame(out, ray.x(), ray.y());
      }
    }
    cam.map = std::move(served);
    cam.embedding = nullptr;
  }
  const std::vector<CameraSamples> want = own_samples(grid, semantic, simulated), got = own_samples(grid, network, ray_model);
  ASSERT_FALSE(want.empty());
  ASSERT_EQ(got.size(), want.size());
  int object_points = 0;
  for (std::size_t c = 0; c < want.size(); ++c) {
    EXPECT_TRUE(got[c].axial_heading);
    EXPECT_FALSE(want[c].axial_heading);
    for (std::size_t p = 0; p * features::kSemanticChannels < want[c].semantic.size(); ++p) {
      const float* w = &want[c].semantic[p * features::kSemanticChannels];
      const float* g = &got[c].semantic[p * features::kSemanticChannels];
      for (int ch : {features::kObjCar, features::kSurfaceDepth, features::kLength, features::kVisibility}) ASSERT_NEAR(g[ch], w[ch], 1e-5);
      float o = 0;
      for (int k = 0; k < features::kNumClasses; ++k) o += w[k];
      if (std::abs(o - 0.8f) > 1e-5f) continue;  // a point near the border: some of its taps fall outside the map
      ++object_points;
      // Blending pixels of different rays is exact where the attributes do not change: bilinear weights reproduce the ray.
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(g[features::kCenterX + k], w[features::kCenterX + k], 1e-5);
      const Eigen::Vector2f gh(g[features::kHeadingX], g[features::kHeadingZ]), wh(w[features::kHeadingX], w[features::kHeadingZ]);
      // The doubled angle is not linear: blended over pixels of slightly different rays it shrinks a little.
      EXPECT_NEAR(std::abs(gh.dot(wh)), wh.squaredNorm(), 0.005f * wh.squaredNorm());
    }
  }
  EXPECT_GT(object_points, 0) << "no object in view: the test checks nothing";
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
