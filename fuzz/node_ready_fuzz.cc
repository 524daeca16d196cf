// NodeReady at the world: a serialized sample, deserialized as a DDS reader
// does, handed to StartGate::accept (the world's entry point for reports)
// from an expected node, then the gate's gaps are computed as the world's
// start loop does. Whatever passes validation must be summarised without
// harm, and memory stays bounded by the expected set.

#include <spdlog/spdlog.h>

#include "fuzz/cdr.h"
#include "sim_harness/world_server/start_gate.h"

using namespace actformer;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static sim::StartGate gate({"ego_0", "agent_1", "conductor"});
  static const sim::WorldEnds world = {{"WorldState", {"ego_0", "agent_1"}}, {"FrameDone", {"ego_0"}}};
  spdlog::set_level(spdlog::level::off);
  auto report = fuzz::from_cdr<msg::NodeReady>(data, size);
  if (!report) return 0;
  (void)gate.accept(*report, report->node());
  (void)gate.accept(*report, "ego_0");
  (void)gate.gaps(world);
  return 0;
}
