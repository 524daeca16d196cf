// The detection head keeps the ego out of its own scene: a candidate centred
// within the ego's footprint (a partner seeing the ego car) is dropped
// before the suppression, so it neither counts nor hides a neighbour; a car
// in the next lane, or ahead, is kept. Nor does it report what lies beyond
// the BEV range.

#include <gtest/gtest.h>

#include "ego/detection_head.h"
#include "tests/support/wire_helpers.h"

namespace actformer::ego {
namespace {

// One car's evidence on a cell, centred at `centre` (ego frame).
void put_car(FusedCell& cell, Eigen::Vector2f centre) {
  cell.objectness[0] = 1.0f;
  cell.center = centre;
  cell.heading = {1, 0};
  cell.size = {4.5f, 1.9f, 1.6f};
  cell.weight = 1;
}

// A fused map with one car's evidence per given centre (ego frame), each on
// the cell that holds it.
std::vector<FusedCell> cars_at(const geometry::BevGridSpec& grid, const std::vector<Eigen::Vector2f>& centres) {
  std::vector<FusedCell> fused(grid.num_cells());
  for (const Eigen::Vector2f& c : centres) {
    const int w = static_cast<int>((c.x() - grid.x_min) / grid.dx());
    const int h = static_cast<int>((c.y() - grid.y_min) / grid.dy());
    put_car(fused[h * grid.cols + w], c);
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

TEST(DetectionHead, ABoxCentreAveragesTheCellsOfOneObject) {
  const geometry::BevGridSpec grid = testing::grid_50();
  std::vector<FusedCell> fused(grid.num_cells());
  put_car(fused[25 * grid.cols + 31], {12.5f, 0.5f});       // the peak
  put_car(fused[25 * grid.cols + 30], {11.9f, 0.5f});       // the same car, 0.6 m off
  fused[25 * grid.cols + 30].objectness[0] = 0.5f;
  put_car(fused[26 * grid.cols + 31], {12.4f, 3.6f});       // another car's edge, 3.1 m off
  fused[26 * grid.cols + 31].objectness[0] = 0.4f;
  const std::vector<BevBox> boxes = detect(grid, fused);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_NEAR(boxes[0].center.x(), (1.0f * 12.5f + 0.5f * 11.9f) / 1.5f, 1e-5f);
  EXPECT_NEAR(boxes[0].center.y(), 0.5f, 1e-5f);
  HeadOptions peak_only;
  peak_only.same_object_m = 0;
  EXPECT_FLOAT_EQ(detect(grid, fused, peak_only)[0].center.x(), 12.5f);
}

TEST(DetectionHead, KeepsToTheBevRange) {
  const geometry::BevGridSpec grid = testing::grid_50();
  std::vector<FusedCell> fused(grid.num_cells());
  put_car(fused[0 * grid.cols + 20], {-9.0f, -51.6f});   // a car beyond the range's edge, seen from its edge row
  put_car(fused[49 * grid.cols + 30], {10.5f, 50.9f});   // a car just inside
  const std::vector<BevBox> boxes = detect(grid, fused);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_FLOAT_EQ(boxes[0].center.y(), 50.9f);
  EXPECT_TRUE(within_range(grid, {51.1f, -51.1f, 0.f})) << "a corner";
  EXPECT_FALSE(within_range(grid, {51.3f, 0.f, 0.f}));
}

}  // namespace
}  // namespace actformer::ego
