#pragma once
// Runs one scenario in one mode on localhost: the world server and one
// process per vehicle (an ego, an agent, or both: vehicle_roles.h) as
// child processes, in lockstep by default. Watches them:
// a child that dies early, SIGINT or SIGTERM stops all of them (SIGTERM,
// then SIGKILL after a grace period). Shows progress (frames done, frames
// per second, ETA) from the FrameDone topic. Writes into `out_dir`: the
// scenario used, every process's log, each ego's records and pictures, and
// summary.json (ego 0's keys, per_ego, the mean over egos, CPU seconds per
// child). With a fault schedule, the schedule (fault_schedule.json)
// and the events as they happened (fault_events.jsonl, also in the summary).

#include <atomic>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/config/vocabulary.h"
#include "actformer/config/scenario.pb.h"
#include "actformer/msg/common_types.h"
#include "common/core/status.h"
#include "common/pubsub/dds/transport_config.h"
#include "sim_harness/launcher/fault_schedule.h"

namespace actformer::launcher {

struct RunSpec {
  config::Scenario scenario;  // connected().count() = number of cars, ego included
  config::RunMode mode = config::MODE_ACTIVE;
  std::vector<uint32_t> egos = {0};  // the vehicles that run an ego (vehicle_roles.h)
  bool separate_roles = false;       // a vehicle that is ego and agent runs as two processes, not actformer_vehicle
  std::string out_dir;
  std::string bin_dir;  // where actformer_world, actformer_agent, actformer_ego are
  pubsub::TransportConfig transport;
  bool lockstep = true;
  double eps = 0;  // the ego's --eps; 0: its selector's own (trained with the weights, or 0.01)
  msg::FeatureCodec codec = msg::CODEC_FP16;
  config::BackboneKind backbone = config::kDefaultBackbone;  // every vehicle's (agents and the ego)
  double pose_deadline_ms = 0;   // 0: 2000 in lockstep, 100 in real time
  double frame_deadline_ms = 0;  // 0: 2000 in lockstep, 80 in real time
  int picture_every = 10;
  std::vector<std::string> ego_args;    // passed through to actformer_ego
  std::vector<std::string> agent_args;  // passed through to every actformer_agent
  std::map<std::string, std::vector<std::string>> child_args;  // extra arguments by child name (agent_2, world, ...)
  std::vector<ProcessFault> process_faults;  // kill / restart / stop / cont children during the run
  // Non-empty: agent K runs in network namespace <link_netns>_a<K>, the ego,
  // world and launcher in <link_netns>_ego (see scripts/v2x-links); UDP only.
  std::string link_netns;
  // Non-empty: a watcher (participant name) the world also waits for before
  // frame 0, as the conductor of a compose scenario (see attached_run.h).
  std::string observer;
  bool mcap = false;                    // each ego writes its run.mcap, each partner <out_dir>/agent_K.mcap, merged at the end (recording_merge.h)
  std::optional<int> foxglove_ws_port;  // the ego serves its channels live here
  // Non-empty: the world and every vehicle replay this recorded scene
  // (--dataset DIR --format F ...) instead of --scenario.
  std::vector<std::string> dataset_args;
};

// The scenario with `cars` connected vehicles (spawns beyond that dropped).
config::Scenario with_cars(config::Scenario scenario, int cars);

// Runs to the end; the summary, or why the run failed.
Result<nlohmann::json> run(const RunSpec& spec, const std::atomic<bool>& stop);

// The folder holding the project's binaries, found from the running executable.
std::string default_bin_dir();

}  // namespace actformer::launcher
