// A camera does not see the car it rides on: the hits of a camera leave out
// the cells whose centre lies under its car, checked against the footprint
// written out by hand (cos and sin of the car's yaw, not the inverse
// transform the code uses), and keep every other cell with its pillar
// validity.

#include <cmath>

#include <gtest/gtest.h>

#include "ego/selection.h"
#include "ego/vehicle_footprint.h"
#include "tests/support/wire_helpers.h"

namespace actformer::ego {
namespace {

// Every cell of the grid, each with a distinct validity.
geometry::CameraHits every_cell(const geometry::BevGridSpec& grid) {
  geometry::CameraHits hits;
  for (int q = 0; q < grid.num_cells(); ++q) {
    hits.cells.push_back(static_cast<uint32_t>(q));
    hits.ref_valid.push_back(static_cast<uint8_t>(1 + q % 15));
  }
  return hits;
}

TEST(VehicleFootprint, TheCellsUnderACarAreLeftOutAndNoOthers) {
  const geometry::BevGridSpec grid = testing::grid_50();
  const double x = 10.3, y = -4.1, yaw = 0.6;
  const VehicleFootprint footprint;  // 5.0 x 2.2 m
  geometry::CameraHits hits = every_cell(grid);
  drop_cells_under(grid, geometry::inverse_rigid(geometry::make_transform({x, y, 0}, yaw)), footprint, hits);
  std::size_t next = 0, under = 0;
  for (int q = 0; q < grid.num_cells(); ++q) {
    const double dx = grid.cell_center_x(q % grid.cols) - x, dy = grid.cell_center_y(q / grid.cols) - y;
    const double along = std::cos(yaw) * dx + std::sin(yaw) * dy, across = -std::sin(yaw) * dx + std::cos(yaw) * dy;
    const bool on_car = std::abs(along) <= 2.5 && std::abs(across) <= 1.1;
    under += on_car;
    const bool kept = next < hits.cells.size() && hits.cells[next] == static_cast<uint32_t>(q);
    EXPECT_NE(kept, on_car) << "cell " << q << " along " << along << " across " << across;
    if (kept) {
      EXPECT_EQ(hits.ref_valid[next++], 1 + q % 15);
    }
  }
  EXPECT_EQ(next, hits.cells.size());
  EXPECT_GE(under, 1u) << "a 5 m car covers at least one 2 m cell centre";
  EXPECT_LE(under, 4u);
}

TEST(VehicleFootprint, NoFootprintKeepsEveryHit) {
  const geometry::BevGridSpec grid = testing::grid_50();
  geometry::CameraHits hits = every_cell(grid);
  drop_cells_under(grid, geometry::Mat4::Identity(), VehicleFootprint{0, 0}, hits);
  EXPECT_EQ(hits, every_cell(grid));
}

TEST(VehicleFootprint, AForwardCameraIsNotAskedAboutItsOwnCar) {
  // A camera over the car's rear looking ahead, pitched down so that
  // its frustum covers the ground under the car's front half.
  const geometry::BevGridSpec grid = testing::grid_50();
  geometry::PinholeCamera camera;
  camera.width = 400, camera.height = 224;
  camera.fx = camera.fy = 200, camera.cx = 200, camera.cy = 112;
  camera.vehicle_T_camera = geometry::camera_mount({-1.0, 0, 3.0}, 0.0, 60.0 * 3.14159265358979 / 180.0);
  const geometry::Mat4 world_T_vehicle = geometry::make_transform({20.5, 7.0, 0}, 0.3);
  const geometry::Mat4 world_T_ego = geometry::Mat4::Identity();
  const PartnerCamera partner{1, 1, 0, camera, world_T_vehicle};
  const CameraSelection kept = score_camera(grid, partner, world_T_ego, nullptr, VehicleFootprint{});
  const CameraSelection all = score_camera(grid, partner, world_T_ego, nullptr, VehicleFootprint{0, 0});
  ASSERT_LT(kept.hits.cells.size(), all.hits.cells.size()) << "the camera's frustum reaches under its car";
  geometry::CameraHits expected = all.hits;
  drop_cells_under(grid, geometry::inverse_rigid(world_T_vehicle), VehicleFootprint{}, expected);
  EXPECT_EQ(kept.hits.cells, expected.cells);
  EXPECT_EQ(kept.scores.size(), kept.hits.cells.size());
}

}  // namespace
}  // namespace actformer::ego
