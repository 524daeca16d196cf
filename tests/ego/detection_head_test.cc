// The detection head keeps the ego out of its own scene: a candidate centred
// within the ego's footprint (a partner seeing the ego car) is dropped
// before the suppression, so it neither counts nor hides a neighbour; a car
// in the next lane, or ahead, is kept.

#include <gtest/gtest.h>

#include "ego/detection_head.h"
#include "tests/support/wire_helpers.h"

namespace actformer::ego {
namespace {

// A fused map with one car's evidence per given centre (ego frame), each on
// the cell that holds it.
std::vector<FusedCell> cars_at(const geometry::BevGridSpec& grid, const std::vector<Eigen::Vector2f>& centres) {
  std::vector<FusedCell> fused(grid.num_cells());
  for (const Eigen::Vector2f& c : centres) {
    const int w = static_cast<int>((c.x() - grid.x_min) / grid.dx());
    const int h = static_cast<int>((c.y() - grid.y_min) / grid.dy());
    FusedCell& cell = fused[h * grid.cols + w];
    cell.objectness[0] = 1.0f;
    cell.center = c;
    cell.heading = {1, 0};
    cell.size = {4.5f, 1.9f, 1.6f};
    cell.weight = 1;
  }
  return fused;
}

TEST(DetectionHead, TheEgoItselfIsNotDetected) {
  const geometry::BevGridSpec grid = testing::grid_50();
  const std::vector<FusedCell> fused = cars_at(grid, {{0.3f, 0.5f}, {12.f, 0.f}, {0.f, -3.5f}});
  const std::vector<BevBox> boxes = detect(grid, fused);
  ASSERT_EQ(boxes.size(), 2u);
  for (const BevBox& b : boxes) EXPECT_FALSE(within_own_footprint(b.center, {})) << b.center.transpose();

  HeadOptions keep_all;
  keep_all.own.length_m = keep_all.own.width_m = 0;
  EXPECT_EQ(detect(grid, fused, keep_all).size(), 3u) << "without a footprint, the ego's own cell is a detection";
}

TEST(DetectionHead, TheFootprintIsARectangleAtTheOrigin) {
  const HeadOptions options;  // 5.0 x 2.2 m
  EXPECT_TRUE(within_own_footprint({2.4f, 1.0f, 0.8f}, options));
  EXPECT_TRUE(within_own_footprint({-2.4f, -1.0f, 0.8f}, options));
  EXPECT_FALSE(within_own_footprint({2.6f, 0.f, 0.8f}, options)) << "a car just ahead";
  EXPECT_FALSE(within_own_footprint({0.f, 1.2f, 0.8f}, options)) << "beside, not on, the ego";
  HeadOptions none;
  none.own.width_m = 0;
  EXPECT_FALSE(within_own_footprint({0.f, 0.f, 0.8f}, none)) << "no footprint: nothing is the ego";
}

}  // namespace
}  // namespace actformer::ego
