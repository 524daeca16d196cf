#pragma once
// The agent's command line beyond what every vehicle process shares: its
// node options (--id, --ring, --egos), how long it lingers, and the
// application faults it can inject into what it perceives
// (vehicle::FaultySensorSource). Names are checked when parsed.

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "agent/agent_node.h"
#include "common/vehicle/faulty_sensor_source.h"

namespace actformer::agent {

struct AgentFlags {
  AgentOptions options;
  std::string stats_path;        // the final counters as JSON (agent_run.h), if given
  double linger_s = 3.0;         // keep serving this long after the last frame
  double no_world_exit_s = 300;  // exit (3) when no frame came for this long; 0: never
  vehicle::ApplicationFaults faults;
  std::string noise_kind = "gauss";
};

// With with_id false, --id is left to the caller (a vehicle process has one
// --id for its agent and its ego).
void add_agent_flags(CLI::App& app, AgentFlags& flags, bool with_id = true);

// The faults the flags ask for, their seed mixed with the agent id; an
// error if they are out of range.
Result<vehicle::ApplicationFaults> application_faults(const AgentFlags& flags);

// `sensors` wrapped in a FaultySensorSource if any fault is asked for
// (logged). `clock`: the agent's clock, whose error shifts the capture
// stamps; give the node the same one (AgentOptions::clock_ns).
std::shared_ptr<vehicle::SensorSource> with_faults(std::shared_ptr<vehicle::SensorSource> sensors,
                                                   const vehicle::ApplicationFaults& faults, uint32_t agent_id,
                                                   std::shared_ptr<const vehicle::VehicleClock> clock = nullptr);

}  // namespace actformer::agent
