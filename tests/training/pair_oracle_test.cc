// The selector's supervision: cell targets from ground truth, the cell error
// and the gain of a pair, by hand; and training frames made by the real
// simulator carry pairs of the hit set with finite gains, some of them
// worth asking.

#include <gtest/gtest.h>

#include <cmath>

#include "common/features/feature_model.h"
#include "common/features/semantic_layout.h"
#include "training/pair_oracle.h"
#include "tests/support/tiny_frame_spec.h"
#include "training/training_frames.h"

namespace actformer::training {
namespace {

ego::GroundTruthBox car_at(float x, float y, float yaw) {
  ego::GroundTruthBox g;
  g.box.object_class = features::kObjCar;
  g.box.center = {x, y, 0.8f};
  g.box.size = {4.5f, 1.8f, 1.5f};
  g.box.yaw = yaw;
  return g;
}

int cell_at(const geometry::BevGridSpec& grid, double x, double y) {
  return static_cast<int>(std::floor((y - grid.y_min) / grid.dy())) * grid.cols + static_cast<int>(std::floor((x - grid.x_min) / grid.dx()));
}

TEST(PairOracle, CellsUnderABoxAndTheCellOfASmallObjectAreTargets) {
  const geometry::BevGridSpec grid;  // 50 x 50 cells of 2.048 m
  ego::GroundTruthBox walker;
  walker.box.object_class = features::kObjPedestrian;
  walker.box.center = {-20.3f, 7.9f, 0.9f};  // its cell's centre is outside its 0.5 m footprint
  walker.box.size = {0.5f, 0.5f, 1.8f};
  const auto targets = cell_targets(grid, {car_at(10.3f, -5.1f, 0.3f), walker});
  EXPECT_EQ(targets[cell_at(grid, 10.3, -5.1)].object_class, features::kObjCar);
  EXPECT_NEAR(targets[cell_at(grid, 10.3, -5.1)].center.x(), 10.3f, 1e-6);
  EXPECT_EQ(targets[cell_at(grid, 10.3 + 2.0 * std::cos(0.3), -5.1 + 2.0 * std::sin(0.3))].object_class, features::kObjCar);  // along the car
  EXPECT_EQ(targets[cell_at(grid, 10.3, -5.1 + 4.0)].object_class, -1);  // beside it
  EXPECT_EQ(targets[cell_at(grid, -20.3, 7.9)].object_class, features::kObjPedestrian);
  int marked = 0;
  for (const CellTarget& t : targets) marked += t.object_class >= 0;
  EXPECT_LE(marked, 8);  // a car covers a few cells, a pedestrian one
}

ego::FusedCell seen(float objectness, Eigen::Vector2f center) {
  ego::FusedCell c;
  c.objectness[features::kObjCar] = objectness;
  c.center = center;
  c.weight = 1;
  return c;
}

TEST(PairOracle, TheCellErrorIsTheObjectnessAndCentreErrors) {
  const CellTarget car{features::kObjCar, {10, 4}};
  EXPECT_FLOAT_EQ(cell_error(seen(1.f, {10, 4}), car, 2.f), 0.f);
  EXPECT_FLOAT_EQ(cell_error(ego::FusedCell{}, car, 2.f), 1.f + 1.f);  // nothing seen: objectness 1 short, no centre
  // 0.5 objectness, 1 m off: (0.5)^2 + 0.5 * (1 / 2) + 0.5.
  EXPECT_FLOAT_EQ(cell_error(seen(0.5f, {11, 4}), car, 2.f), 0.25f + 0.25f + 0.5f);
  EXPECT_FLOAT_EQ(cell_error(seen(0.3f, {0, 0}), CellTarget{}, 2.f), 0.09f);  // a false alarm on an empty cell
}

TEST(PairOracle, APartnerHelpsWhereTheEgoIsWrongAndNotWhereItIsRight) {
  const CellTarget car{features::kObjCar, {10, 4}};
  std::vector<CellTarget> targets = {car, CellTarget{}, car};
  const std::vector<ego::FusedCell> own = {ego::FusedCell{}, seen(0.7f, {0, 0}), seen(0.9f, {10, 4})};
  const std::vector<ego::FusedCell> with = {seen(0.8f, {10.2f, 4}), seen(0.1f, {0, 0}), seen(0.9f, {10, 4})};
  const std::vector<float> gains = pair_gains(own, with, targets, {0, 1, 2}, 2.f);
  EXPECT_GT(gains[0], 1.0f);   // an object the ego missed
  EXPECT_NEAR(gains[1], 0.49f - 0.01f, 1e-5);  // a false alarm the partner sees empty
  EXPECT_FLOAT_EQ(gains[2], 0.f);  // the ego already knew
  const std::vector<float> misled = pair_gains(with, own, targets, {0, 1, 2}, 2.f);
  EXPECT_LT(misled[0], -1.0f);  // the same views the other way round mislead
}

TEST(TrainingFrames, SimulatedFramesCarryLabelledPairsOfEveryPartnerCamera) {
  auto model = features::load_feature_model("");
  ASSERT_TRUE(model.is_ok());
  auto frames = make_training_frames(testing::tiny_frame_spec(1, 2), *model, config::BACKBONE_SIM);
  ASSERT_TRUE(frames.is_ok()) << frames.status().message();
  ASSERT_EQ(frames->size(), 2u);  // two egos of one world frame
  for (const TrainingFrame& f : *frames) {
    EXPECT_EQ(f.queries.rows(), model->embedding->rows());
    EXPECT_EQ(f.queries.cols(), 2500);
    EXPECT_GE(f.ego_to_image.size(), 6u) << "two partners of six cameras: those whose frustum meets the grid";
    EXPECT_LE(f.ego_to_image.size(), 12u);
    ASSERT_FALSE(f.pairs.empty());
    int helpful = 0;
    for (const PairExample& p : f.pairs) {
      ASSERT_LT(p.cell, 2500u);
      ASSERT_LT(p.camera, f.ego_to_image.size());
      ASSERT_TRUE(std::isfinite(p.gain));
      helpful += p.gain > 0.05f;
    }
    EXPECT_GT(helpful, 0) << f.source << ": some partner sees something the ego misses";
  }
  EXPECT_FALSE(parse_frame_spec("intersection").is_ok());
  EXPECT_FALSE(parse_frame_spec("intersection:x").is_ok());
  auto parsed = parse_frame_spec("scale:201,202:10");
  ASSERT_TRUE(parsed.is_ok());
  EXPECT_EQ(parsed->seeds, (std::vector<uint64_t>{201, 202}));
  EXPECT_EQ(parsed->cars, 10);
}

}  // namespace
}  // namespace actformer::training
