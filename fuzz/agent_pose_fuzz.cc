// AgentPose at the ego: a serialized sample, deserialized as a DDS reader
// does, handed to EgoNode::on_pose (the subscription's entry point) of an
// ego that pairs frames with agent 1. Every 64 inputs the ego runs a frame,
// so forged poses meet the frame protocol. The pose table must stay
// bounded.

#include <cstdlib>

#include <spdlog/spdlog.h>

#include "common/pubsub/inproc/inproc_bus.h"
#include "ego/ego_node.h"
#include "fuzz/cdr.h"
#include "fuzz/fuzz_context.h"

using namespace actformer;

namespace {

struct Ego {
  std::shared_ptr<pubsub::InProcessHub> hub = std::make_shared<pubsub::InProcessHub>();
  pubsub::InProcessBus bus{"ego_0", hub};
  int64_t now_ns = 0;
  uint64_t frame = fuzz::kFrame;
  std::unique_ptr<ego::EgoNode> node;
  Ego() {
    const fuzz::Context context;
    ego::EgoOptions options;
    options.partners = {1, 2};
    options.grid = fuzz::grid();
    options.model = context.model;
    options.mode = config::MODE_ALL_HIT;
    options.now_ns = [this] { return now_ns; };
    node = std::move(ego::EgoNode::create(bus, options, std::make_shared<testing::FakeSensors>(0, fuzz::ego_pose(), context.model)).value());
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static Ego ego;
  static uint64_t inputs = 0;
  spdlog::set_level(spdlog::level::off);
  auto pose = fuzz::from_cdr<msg::AgentPose>(data, size);
  if (!pose) return 0;
  ego.node->on_pose(*pose);
  if (++inputs % 64 == 0) {
    ego.node->on_frame({ego.frame++, 0, false});
    ego.now_ns += 1'000'000'000;  // past every deadline
    ego.node->tick();
    ego.hub->drain();
  }
  return 0;
}
