#include "agent/agent_run.h"

#include <chrono>
#include <thread>

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "common/pubsub/messages.h"

namespace actformer::agent {

int serve_until_done(const AgentNode& node, const std::string& name, const ServeLimits& limits) {
  using Clock = std::chrono::steady_clock;
  auto last_frame_at = Clock::time_point::max();
  auto last_progress = Clock::now();
  uint64_t frames_seen = 0;
  while (!(limits.stop_requested && limits.stop_requested())) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (const uint64_t accepted = limits.frames_seen(); accepted != frames_seen) {
      frames_seen = accepted;
      last_progress = Clock::now();
    } else if (limits.no_world_exit_s > 0 && Clock::now() - last_progress > std::chrono::duration<double>(limits.no_world_exit_s)) {
      spdlog::error("{}: no frame from the world for {} s; exiting", name, limits.no_world_exit_s);
      return 3;
    }
    if (node.saw_last_frame() && last_frame_at == Clock::time_point::max()) last_frame_at = Clock::now();
    if (Clock::now() - last_frame_at > std::chrono::duration<double>(limits.linger_s)) break;
  }
  return 0;
}

nlohmann::json agent_stats(const AgentNode& node) {
  const AgentCounters& c = node.counters();
  nlohmann::json per_ego = nlohmann::json::object();
  for (const auto& [ego, e] : node.serving_by_ego()) {
    per_ego[std::to_string(ego)] = {{"requests", e.requests},         {"served", e.served},
                                    {"dropped_late", e.dropped_late}, {"dropped_full", e.dropped_full}, {"expired_unsent", e.expired_unsent},
                                    {"parts_written", e.parts_written}, {"parts_expired", e.parts_expired}, {"repeats", e.repeats},       {"repeats_served", e.repeats_served},
                                    {"wait_ms_max", e.wait_ms_max},   {"wait_ms_mean", e.served + e.dropped_late > 0 ? e.wait_ms_total / static_cast<double>(e.served + e.dropped_late) : 0.0}};
  }
  return {{"frames", c.frames.load()},
          {"frames_skipped", c.frames_skipped.load()},
          {"requests", c.requests.load()},
          {"responses_ok", node.server().count(msg::RESPONSE_OK)},
          {"stale_requests", c.stale_requests.load()},
          {"handler_exceptions", c.handler_exceptions.load()},
          {"per_ego", per_ego}};
}

std::string agent_summary(const AgentNode& node, uint64_t bad_world_states, uint64_t callback_exceptions) {
  const AgentCounters& c = node.counters();
  return fmt::format(
      "{} frames, {} skipped, {} bad world states, {} requests ({} ok), {} handler exceptions, {} callback exceptions, "
      "{} malformed samples, {} corrupt samples, {} requests from egos over the limit, {} stale requests dropped",
      c.frames.load(), c.frames_skipped.load(), bad_world_states, c.requests.load(), node.server().count(msg::RESPONSE_OK),
      c.handler_exceptions.load(), callback_exceptions, pubsub::malformed_samples_total(), pubsub::corrupt_samples_total(),
      c.dropped_unknown_ego.load(), c.stale_requests.load());
}

}  // namespace actformer::agent
