#include "agent/agent_flags.h"

#include <spdlog/spdlog.h>

namespace actformer::agent {

void add_agent_flags(CLI::App& app, AgentFlags& flags, bool with_id) {
  AgentOptions& o = flags.options;
  vehicle::ApplicationFaults& f = flags.faults;
  if (with_id) {
    app.add_option("--id", o.agent_id, "connected vehicle index of this agent (0..N-1; vehicle 0 serves when other vehicles are egos)")
        ->required()
        ->check(CLI::Range(0, 1 << 20));
  }
  app.add_option("--ring", o.ring_frames, "frames of features to keep")->check(CLI::Range(1, 64));
  app.add_option("--egos", o.egos, "the egos that ask this agent: response topics opened up front, and the paths frame 0 waits for")
      ->delimiter(',');
  app.add_option("--agent-stats", flags.stats_path, "write the final counters (per ego: requests, served, dropped, waits) as JSON here");
  app.add_option("--linger", flags.linger_s, "seconds to keep serving after the last frame");
  app.add_option("--no-world-exit", flags.no_world_exit_s, "exit with 3 when no frame arrived for this many seconds (0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--pose-noise-m", f.position_std_m, "application fault: std of the published pose's x and y error (m)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--pose-noise-deg", f.yaw_std_deg, "application fault: std of the published pose's yaw error (deg)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--pose-noise-kind", flags.noise_kind, "gauss or laplace")->check(CLI::IsMember({"gauss", "laplace"}));
  app.add_option("--pose-noise-seed", f.seed, "seed of the pose noise (mixed with the agent id)");
  app.add_option("--answer-delay-frames", f.delay_frames, "application fault: answer frame f with the frame captured k frames earlier")
      ->check(CLI::Range(0, 10));
  app.add_option("--clock-skew-ms", f.clock_skew_ms,
                 "application fault: this agent's clock runs this much ahead (capture stamps and clock-exchange stamps)");
  app.add_option("--clock-drift-ppm", f.clock_drift_ppm, "application fault: and gains this many parts per million from the start");
}

Result<vehicle::ApplicationFaults> application_faults(const AgentFlags& flags) {
  vehicle::ApplicationFaults faults = flags.faults;
  faults.noise = flags.noise_kind == "laplace" ? vehicle::ApplicationFaults::Noise::kLaplace : vehicle::ApplicationFaults::Noise::kGaussian;
  faults.seed = faults.seed * 1000003 + flags.options.agent_id;
  if (Status s = faults.validate(); !s.is_ok()) return s;
  return faults;
}

std::shared_ptr<vehicle::SensorSource> with_faults(std::shared_ptr<vehicle::SensorSource> sensors,
                                                   const vehicle::ApplicationFaults& faults, uint32_t agent_id,
                                                   std::shared_ptr<const vehicle::VehicleClock> clock) {
  if (!faults.any()) return sensors;
  spdlog::warn("agent_{}: application faults: pose noise {} m / {} deg ({}), answer delay {} frames, clock skew {} ms, drift {} ppm",
               agent_id, faults.position_std_m, faults.yaw_std_deg,
               faults.noise == vehicle::ApplicationFaults::Noise::kLaplace ? "laplace" : "gauss", faults.delay_frames, faults.clock_skew_ms,
               faults.clock_drift_ppm);
  return std::make_shared<vehicle::FaultySensorSource>(std::move(sensors), faults, std::move(clock));
}

}  // namespace actformer::agent
