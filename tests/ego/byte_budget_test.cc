// The byte budget: the highest-I pairs that fit are kept, over all of a
// partner's cameras and no other partner's; a cheaper pair further down
// still fits; the receive budget does the same over every partner; and the
// automatic budget follows the link.

#include <gtest/gtest.h>

#include "ego/byte_budget.h"

namespace actformer::ego {
namespace {

CameraSelection camera(uint32_t agent, uint32_t camera_id, std::vector<uint32_t> cells, std::vector<float> scores,
                       std::vector<uint8_t> valid) {
  CameraSelection sel;
  sel.camera.agent_id = agent;
  sel.camera.camera_id = camera_id;
  sel.kept_cells = std::move(cells);
  sel.kept_scores = std::move(scores);
  sel.kept_ref_valid = std::move(valid);
  return sel;
}

TEST(ByteBudget, PairCostIsPointsTimesChannelsPlusValidity) {
  EXPECT_EQ(pair_cost_bytes(0b1011, 4, 256, 2), 3u * 256 * 2 + 1);
  EXPECT_EQ(pair_cost_bytes(0b1, 8, 16, 1), 16u + 1);
}

TEST(ByteBudget, KeepsTheHighestScoresThatFit) {
  // 10 channels, fp16: one valid point costs 21 bytes, two cost 41.
  std::vector<CameraSelection> sels = {
      camera(1, 0, {3, 5, 9}, {0.9f, 0.2f, 0.5f}, {0b1, 0b1, 0b11}),
      camera(1, 1, {4, 7}, {0.8f, 0.1f}, {0b1, 0b1}),
      camera(2, 0, {1, 2}, {0.01f, 0.02f}, {0b1, 0b1}),  // another partner: untouched
  };
  const std::map<uint32_t, int> channels = {{0, 10}, {1, 10}};
  // Budget 90: 0.9 (21), 0.8 (21), then 0.5 costs 41 -> 83; 0.2 (21) no longer fits; 0.1 neither.
  const std::size_t spent = keep_within_budget(sels, 1, 90, 2, channels, 2);
  EXPECT_EQ(spent, 83u);
  EXPECT_EQ(sels[0].kept_cells, (std::vector<uint32_t>{3, 9})) << "ascending, as requests need";
  EXPECT_EQ(sels[0].kept_scores, (std::vector<float>{0.9f, 0.5f}));
  EXPECT_EQ(sels[0].kept_ref_valid, (std::vector<uint8_t>{0b1, 0b11}));
  EXPECT_EQ(sels[1].kept_cells, (std::vector<uint32_t>{4}));
  EXPECT_EQ(sels[2].kept_cells.size(), 2u);
}

TEST(ByteBudget, ACheaperPairFurtherDownStillFits) {
  std::vector<CameraSelection> sels = {camera(1, 0, {1, 2, 3}, {0.9f, 0.8f, 0.7f}, {0b1, 0b1111, 0b1})};
  keep_within_budget(sels, 1, 50, 4, {{0, 10}}, 2);  // 21 + (81: no) + 21
  EXPECT_EQ(sels[0].kept_cells, (std::vector<uint32_t>{1, 3}));
}

TEST(ByteBudget, TheReceiveBudgetKeepsTheHighestScoresOverEveryPartner) {
  // Partner 1 serves 10 channels (21 bytes a point at fp16), partner 2 serves 4 (9 bytes).
  std::vector<CameraSelection> sels = {
      camera(1, 0, {3, 5}, {0.9f, 0.2f}, {0b1, 0b1}),
      camera(2, 0, {1, 2, 6}, {0.7f, 0.3f, 0.1f}, {0b1, 0b11, 0b1}),
      camera(2, 1, {4}, {0.5f}, {0b1}),
  };
  const WireChannelsByAgent channels = {{1, {{0, 10}}}, {2, {{0, 4}, {1, 4}}}};
  // Budget 50: 0.9 (21), 0.7 (9), 0.5 (9) -> 39; 0.3 costs 17, no; 0.2 costs 21, no; 0.1 (9) -> 48.
  const std::size_t spent = keep_within_receive_budget(sels, 50, 2, channels, 2);
  EXPECT_EQ(spent, 48u);
  EXPECT_EQ(sels[0].kept_cells, (std::vector<uint32_t>{3}));
  EXPECT_EQ(sels[1].kept_cells, (std::vector<uint32_t>{1, 6})) << "ascending, as requests need";
  EXPECT_EQ(sels[1].kept_scores, (std::vector<float>{0.7f, 0.1f}));
  EXPECT_EQ(sels[2].kept_cells, (std::vector<uint32_t>{4}));
  // A partner whose channels are unknown costs only its validity bits.
  std::vector<CameraSelection> unknown = {camera(3, 0, {1}, {0.5f}, {0b1})};
  EXPECT_EQ(keep_within_receive_budget(unknown, 1, 2, channels, 2), 1u);
}

TEST(ByteBudget, FixedBudgetIsTheFlag) {
  LinkBudget fixed({.fixed_bytes = 5000}, 80);
  fixed.on_timeout(1);
  EXPECT_EQ(fixed.budget_for(1), 5000u);
  LinkBudget none({}, 80);
  EXPECT_EQ(none.budget_for(1), 0u) << "no budget: unlimited";
}

TEST(ByteBudget, AutomaticBudgetFollowsTheLinkWithinLimits) {
  LinkBudgetOptions o;
  o.automatic = true;
  o.fill = 0.5;
  o.initial_bytes = 100'000;
  o.min_bytes = 10'000;
  LinkBudget b(o, 100);
  EXPECT_EQ(b.budget_for(1), 100'000u);
  // 100 kB in 20 ms: 5 kB/ms -> 0.5 * 100 ms * 5 kB/ms = 250 kB, capped at x2.
  b.on_response(1, 100'000, 20);
  EXPECT_EQ(b.budget_for(1), 200'000u);
  // 200 kB in 200 ms: 1 kB/ms -> 50 kB, floored at /2 = 100 kB.
  b.on_response(1, 200'000, 200);
  EXPECT_EQ(b.budget_for(1), 100'000u);
  // 100 kB in 80 ms: 1.25 kB/ms -> 62.5 kB, within limits.
  b.on_response(1, 100'000, 80);
  EXPECT_EQ(b.budget_for(1), 62'500u);
  for (int i = 0; i < 10; ++i) b.on_timeout(1);
  EXPECT_EQ(b.budget_for(1), 10'000u) << "never below the minimum";
  EXPECT_EQ(b.budget_for(2), 100'000u) << "per partner";
}

}  // namespace
}  // namespace actformer::ego
