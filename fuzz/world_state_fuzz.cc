// WorldState at a vehicle: a serialized sample, deserialized as a DDS
// reader does, handed to WorldFeed::accept (the subscription's entry point
// that the agent and the ego wire in), which validates it, stores it and
// ticks the node. The simulated sensors then render the accepted frame, so
// whatever passes validation must render without harm.

#include <spdlog/spdlog.h>

#include "common/pubsub/inproc/inproc_bus.h"
#include "fuzz/cdr.h"
#include "fuzz/fuzz_context.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/sensors/simulated_sensors.h"
#include "sim_harness/sensors/world_feed.h"

using namespace actformer;

namespace {

struct Vehicle {
  std::shared_ptr<pubsub::InProcessHub> hub = std::make_shared<pubsub::InProcessHub>();
  pubsub::InProcessBus bus{"agent_1", hub};
  std::shared_ptr<sim::WorldHistory> history = std::make_shared<sim::WorldHistory>(4);
  std::unique_ptr<sim::SimulatedSensors> sensors;
  std::unique_ptr<sim::WorldFeed> feed;
  Vehicle() {
    const config::Scenario scenario = fuzz::world_scenario(*sim::load_scenario("intersection"));
    sensors = std::make_unique<sim::SimulatedSensors>(scenario, 1, history, *features::load_feature_model());
    feed = std::move(sim::WorldFeed::create(bus, scenario, 1, history, [this](const vehicle::FrameTick& tick) {
                       (void)sensors->capture(tick);
                     }).value());
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static Vehicle vehicle;
  spdlog::set_level(spdlog::level::off);
  auto state = fuzz::from_cdr<msg::WorldState>(data, size);
  if (!state) return 0;
  (void)vehicle.feed->accept(*state);
  return 0;
}
