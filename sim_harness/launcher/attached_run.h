#pragma once
// One run whose processes the launcher does not start: each is its own
// host (a compose service), started by `actformer_launch --only NAME`, and
// a conductor, `actformer_launch --attach`, that watches and summarizes.
// All of them share the run folder (a volume) and compute the same
// command lines and scenario the localhost launcher would, so a compose run
// differs from a localhost run only in its network.

#include <atomic>
#include <string>

#include <nlohmann/json.hpp>

#include "common/core/status.h"
#include "sim_harness/launcher/launcher.h"

namespace actformer::launcher {

inline constexpr const char* kConductor = "conductor";
inline constexpr const char* kAnyAgent = "agent_auto";
// Where the conductor asks the host to apply a due process fault: one JSON
// object per line ({"action": "kill", "target": "agent_2", ...}) in the
// run folder; scripts/compose acts on the target's container.
inline constexpr const char* kFaultRequests = "fault_requests.jsonl";

// Replaces this process with child `name` (world, ego, agent_K, or
// agent_auto: the lowest agent id no other replica has claimed) of the run,
// after writing the scenario into the run folder. Returns only on error.
Status exec_child(const RunSpec& spec, const std::string& name);

// Watches the run as participant kConductor (the world waits for it before
// frame 0): progress from FrameDone, then, once the ego has written its
// stats, the run's summary.json. Scheduled process faults, when due, go to
// kFaultRequests and into the summary. Fails when no frame is done within
// `start_timeout_s`, or none for `stall_timeout_s` after that.
Result<nlohmann::json> observe(const RunSpec& spec, const std::atomic<bool>& stop, double start_timeout_s = 180,
                               double stall_timeout_s = 90);

}  // namespace actformer::launcher
