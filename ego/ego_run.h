#pragma once
// The ego process's life after wiring: tick the node on its worker until
// the world's last frame is done (or a stop is asked for, or no frame came
// for idle_exit_s), then drain the worker and wait for the last FrameDone
// to be acknowledged. And the node's counters as the stats JSON's keys.

#include <functional>

#include <nlohmann/json.hpp>

#include "common/core/worker.h"
#include "ego/ego_node.h"

namespace actformer::ego {

struct RunLimits {
  double idle_exit_s = 0;               // 0: wait for frames forever
  std::function<bool()> stop_requested; // polled every 5 ms
};

// Runs `ego` (all of whose calls go through `worker`) to the end of the run.
void run_until_done(EgoNode& ego, Worker& worker, const RunLimits& limits);

// frames, frame_outcomes (per frame and partner), pose_rejections (per
// pose), partner_outcomes (both together: the old key, kept for one
// release), stray_responses, bad_agent_timing, forged_samples,
// handler_exceptions, clocks (clock_stats).
nlohmann::json ego_stats(const EgoNode& ego);

// The partners' clock estimates, {"partners": {"<agent>": {offset_ms,
// uncertainty_ms, delay_ms, exchanges}}, "exchanges": {used, unstamped,
// out_of_range, not_causal, unknown_request, too_many_agents}}.
nlohmann::json clock_stats(const PartnerClocks& clocks);

}  // namespace actformer::ego
