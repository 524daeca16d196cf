// QueryRequest at the agent: a serialized sample, deserialized as a DDS
// reader does, handed to AgentNode::on_request (the subscription's entry
// point) of an agent holding frame 3. The agent must answer or refuse it,
// never crash, and its per-request cost stays within RequestLimits.

#include <spdlog/spdlog.h>

#include "agent/agent_node.h"
#include "common/pubsub/inproc/inproc_bus.h"
#include "fuzz/cdr.h"
#include "fuzz/fuzz_context.h"

using namespace actformer;

namespace {

struct Agent {
  std::shared_ptr<pubsub::InProcessHub> hub = std::make_shared<pubsub::InProcessHub>();
  pubsub::InProcessBus bus{"agent_1", hub};
  std::unique_ptr<agent::AgentNode> node;
  Agent() {
    const fuzz::Context context;
    agent::AgentOptions options;
    options.agent_id = 1;
    node = std::move(agent::AgentNode::create(bus, options,
                                              std::make_shared<testing::FakeSensors>(1, fuzz::agent_pose(), context.model))
                         .value());
    node->on_frame({fuzz::kFrame, 0, false});
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static Agent agent;
  spdlog::set_level(spdlog::level::off);
  auto request = fuzz::from_cdr<msg::QueryRequest>(data, size);
  if (!request) return 0;
  agent.node->on_request(*request);
  agent.hub->drain();
  return 0;
}
