// PSA fusion's normaliser on hand-made cases.

#include <gtest/gtest.h>

#include "common/geometry/pinhole_camera.h"
#include "ego/psa_fusion.h"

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
  PsaFusion fusion(grid);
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
  PsaFusion fusion(grid);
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
  PsaFusion fusion(grid);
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
  PsaFusion fusion(grid, 2.0f);
  // The sample says the car is 20 m from the cell: attention ~ exp(-50).
  const Eigen::Vector3f far(float(grid.cell_center_x(1)) + 20, float(grid.cell_center_y(1)), 0.8f);
  fusion.add({1, geometry::Mat4::Identity(), {5}, {1.f}, {1}, car_sample(1.f, far)});
  EXPECT_LT(fusion.fuse()[5].objectness[0], 1e-6);
}

}  // namespace
}  // namespace actformer::ego
