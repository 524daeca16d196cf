#pragma once
// The agent process's life after wiring: serve until the world's last frame
// plus the linger time, or a stop request, or no frame for no_world_exit_s
// (exit status 3: the world is gone). Then the node's counters, logged.

#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "agent/agent_node.h"

namespace actformer::agent {

struct ServeLimits {
  double linger_s = 3.0;
  double no_world_exit_s = 300;          // 0: never
  std::function<uint64_t()> frames_seen; // frames the world feed accepted so far
  std::function<bool()> stop_requested;  // polled every 50 ms
};

// The exit status: 0, or 3 when the world stopped sending frames.
int serve_until_done(const AgentNode& node, const std::string& name, const ServeLimits& limits);

// The node's counters as JSON: frames, requests, responses by status, and
// per_ego (EgoServing, with wait_ms_mean).
nlohmann::json agent_stats(const AgentNode& node);

// One line of the node's counters and the process's sample counters.
std::string agent_summary(const AgentNode& node, uint64_t bad_world_states, uint64_t callback_exceptions);

}  // namespace actformer::agent
