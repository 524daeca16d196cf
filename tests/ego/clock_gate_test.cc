// The age gate on estimated clocks, over the in-process bus with a
// hand-driven clock: a partner whose whole clock runs 2 s ahead (capture
// stamps and exchange stamps, one vehicle::VehicleClock) is asked from its
// first frame and fused every frame; the gate then measures ages in ego time,
// so one whose captures are 400 ms old is refused as stale_pose, not as
// future_pose as its raw stamps would say; a peer that does not stamp is
// used, never timed; without the bootstrap bound the raw gate holds.

#include "agent/agent_node.h"
#include "common/vehicle/faulty_sensor_source.h"
#include "ego/ego_run.h"
#include "tests/ego/ego_protocol_fixture.h"

namespace actformer::ego {
namespace {

class ClockGate : public EgoProtocol {
 protected:
  // Agent `id` whose clock is the test's clock plus `faults`' clock error,
  // and whose sensors answer with the frame `faults.delay_frames` old.
  std::unique_ptr<agent::AgentNode> skewed_agent(pubsub::Bus& bus, uint32_t id, vehicle::ApplicationFaults faults) {
    auto clock = std::make_shared<const vehicle::VehicleClock>(faults.clock(), [this] { return now_ns_; });
    agent::AgentOptions options;
    options.agent_id = id;
    options.feature_model = model_.name();
    options.feature_model_digest = model_.digest;
    options.clock_ns = [clock] { return clock->now_ns(); };
    auto sensors = std::make_shared<vehicle::FaultySensorSource>(std::make_shared<FakeSensors>(id, vehicle_pose(id), model_), faults, clock);
    auto node = agent::AgentNode::create(bus, options, sensors);
    EXPECT_TRUE(node.is_ok());
    agents_.push_back(node->get());
    return std::move(node).value();
  }
  void use_ego(EgoOptions options) {
    ego_.reset();
    options.clock_ns = [this] { return now_ns_; };
    ego_ = make_ego(ego_bus_, std::move(options));
    ASSERT_TRUE(ego_);
  }
  pubsub::InProcessBus agent2_bus_{"agent_2", hub_};
};

vehicle::ApplicationFaults skew(double ms, uint32_t delay_frames = 0) {
  vehicle::ApplicationFaults f;
  f.clock_skew_ms = ms;
  f.delay_frames = delay_frames;
  return f;
}

TEST_F(ClockGate, PartnerTwoSecondsAheadIsFusedFromItsFirstFrame) {
  use_ego(base_options());
  auto a1 = skewed_agent(agent1_bus_, 1, skew(0));  // on the test's clock, as the ego
  auto a2 = skewed_agent(agent2_bus_, 2, skew(2000));
  for (int frame = 0; frame < 4; ++frame) {
    run_frame();
    EXPECT_EQ(outcome_of(1), "ok") << "frame " << frame;
    EXPECT_EQ(outcome_of(2), "ok") << "frame " << frame;
    ASSERT_TRUE(partner(1).has_clock_offset_ms() && partner(2).has_clock_offset_ms()) << "frame " << frame;
    EXPECT_NEAR(partner(2).clock_offset_ms(), 2000.0, 0.01);
    EXPECT_NEAR(partner(1).clock_offset_ms(), 0.0, 0.01);
    EXPECT_EQ(partner(2).clock_samples(), static_cast<uint32_t>(frame + 1));
  }
  const auto estimate = ego_->clocks().estimate(2);
  ASSERT_TRUE(estimate);
  EXPECT_EQ(estimate->exchanges, 4u);
  const nlohmann::json stats = ego_stats(*ego_);
  EXPECT_NEAR(stats["clocks"]["partners"]["2"]["offset_ms"].get<double>(), 2000.0, 0.01);
  EXPECT_EQ(stats["clocks"]["exchanges"]["used"].get<uint64_t>(), 8u);
}

// Raw, agent 2's captures look 1.6 s in the future; in ego time they are
// 400 ms old from frame 2 on (two frames of 200 ms late).
TEST_F(ClockGate, TheGateMeasuresAgesInEgoTime) {
  use_ego(base_options());
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = skewed_agent(agent2_bus_, 2, skew(2000, 2));
  run_frame();  // no estimate yet: the widened bound lets the first exchange happen
  EXPECT_EQ(outcome_of(2), "ok");
  run_frame();  // 200 ms old, within the 250 ms gate
  EXPECT_EQ(outcome_of(2), "ok");
  for (int frame = 2; frame < 5; ++frame) {
    run_frame();
    EXPECT_EQ(outcome_of(2), "stale_pose") << "frame " << frame;
    EXPECT_EQ(outcome_of(1), "ok");
  }
}

TEST_F(ClockGate, WithoutTheBootstrapBoundTheRawGateHolds) {
  EgoOptions options = base_options();
  options.max_clock_offset_ms = 0;
  use_ego(options);
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = skewed_agent(agent2_bus_, 2, skew(500));
  for (int frame = 0; frame < 3; ++frame) {
    run_frame();
    EXPECT_EQ(outcome_of(2), "future_pose");
    EXPECT_FALSE(partner(2).has_clock_offset_ms());
  }
}

// A partner stuck on a wrong estimate is measured again: its clock steps
// after the estimate was made, the gate refuses it AgeGate::kForgetAfterRefused
// frames, then the estimate is dropped and the next frame asks it again.
TEST_F(ClockGate, AnEstimateTheGateKeepsRefusingIsMeasuredAgain) {
  use_ego(base_options());
  auto a1 = make_agent(agent1_bus_, 1);
  auto a2 = skewed_agent(agent2_bus_, 2, skew(0));
  run_frame();
  ASSERT_EQ(outcome_of(2), "ok");
  agents_.pop_back();  // agent 2, made last, restarts:
  a2.reset();
  auto stepped = skewed_agent(agent2_bus_, 2, skew(900));  // restarted with its clock 900 ms ahead
  for (int frame = 1; frame <= AgeGate::kForgetAfterRefused; ++frame) {
    run_frame();
    EXPECT_EQ(outcome_of(2), "future_pose") << "frame " << frame;
  }
  run_frame();
  EXPECT_EQ(outcome_of(2), "ok");
  EXPECT_NEAR(partner(2).clock_offset_ms(), 900.0, 0.01);
}

// A peer that does not take part (0 stamps, as the Cyclone peer wrote before
// it stamped) is used as before; its exchanges are counted, never estimated.
TEST_F(ClockGate, UnstampedResponsesAreUsedButNotTimed) {
  use_ego(base_options());
  auto a1 = make_agent(agent1_bus_, 1);
  InterceptedPartner a2(*this, hub_, 2);
  private_hubs_.push_back(a2.private_hub);
  a2.rewrite = [](msg::FeatureResponse& r) {
    r.request_received_stamp_ns(0);
    r.sent_stamp_ns(0);
  };
  for (int frame = 0; frame < 2; ++frame) {
    run_frame();
    EXPECT_EQ(outcome_of(2), "ok");
    EXPECT_FALSE(partner(2).has_clock_offset_ms());
  }
  EXPECT_EQ(ego_->clocks().counters().unstamped, 2u);
  EXPECT_FALSE(ego_->clocks().estimate(2));
}

}  // namespace
}  // namespace actformer::ego
