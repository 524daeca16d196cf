// The world feeds of one vehicle process: two nodes (its agent and its
// ego), a feed each, one history. Each feed ticks its own node once per
// frame, whichever stored the frame first; a repeated sample ticks nobody.

#include <gtest/gtest.h>

#include "common/pubsub/inproc/inproc_bus.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/sensors/world_feed.h"

namespace actformer::sim {
namespace {

TEST(WorldFeed, TwoFeedsOverOneHistoryEachTickTheirNode) {
  auto scenario = load_scenario(kDefaultScenario);
  ASSERT_TRUE(scenario.is_ok());
  auto world = World::create(*scenario);
  ASSERT_TRUE(world.is_ok());
  auto hub = std::make_shared<pubsub::InProcessHub>();
  pubsub::InProcessBus agent_bus{"agent_1", hub}, ego_bus{"ego_1", hub};
  auto history = std::make_shared<WorldHistory>();
  std::vector<uint64_t> agent_ticks, ego_ticks;
  auto agent_feed = WorldFeed::create(agent_bus, *scenario, 1, history, [&](const vehicle::FrameTick& t) { agent_ticks.push_back(t.frame_id); });
  auto ego_feed = WorldFeed::create(ego_bus, *scenario, 1, history, [&](const vehicle::FrameTick& t) { ego_ticks.push_back(t.frame_id); });
  ASSERT_TRUE(agent_feed.is_ok() && ego_feed.is_ok());
  for (int f = 0; f < 3; ++f) {
    msg::WorldState state = world->to_message();
    state.run_id(5);
    // The ego's feed first on frame 1, the agent's first otherwise.
    WorldFeed* first = f == 1 ? ego_feed->get() : agent_feed->get();
    WorldFeed* second = f == 1 ? agent_feed->get() : ego_feed->get();
    ASSERT_TRUE(first->accept(state).is_ok());
    ASSERT_TRUE(second->accept(state).is_ok());
    ASSERT_TRUE(second->accept(state).is_ok());  // the same sample again: no tick
    world->step();
  }
  EXPECT_EQ(agent_ticks, (std::vector<uint64_t>{0, 1, 2}));
  EXPECT_EQ(ego_ticks, (std::vector<uint64_t>{0, 1, 2}));
  EXPECT_NE(history->find(2), nullptr);
}

}  // namespace
}  // namespace actformer::sim
