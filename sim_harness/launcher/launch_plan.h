#pragma once
// The launcher's command line and what it plans from it, before any
// process starts: every name (modes, codec) and number (car counts, eps) is
// checked when the command line is parsed, so `--modes active,bogus` fails
// at once instead of after the active run. The plan is the list of runs:
// each mode for each car count (one car: single and active only, nobody to
// ask otherwise), points of a sweep beyond the main scenario's spawns on
// the sweep scenario, then the eps sweep; each with its run folder
// (run_folder.h) and the transport it needs (choose_transport).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/config/vocabulary.h"
#include "sim_harness/replay/dataset_flags.h"
#include "sim_harness/launcher/launcher.h"
#include "sim_harness/launcher/run_folder.h"

namespace actformer::launcher {

struct LaunchFlags {
  std::string scenario;  // default: the built-in default scenario
  std::string modes = "single,all_hit,active,feature_map";
  std::string egos = "0";  // all, none or vehicle ids (vehicle_roles.h)
  bool separate_roles = false;
  int cars = 0;          // 0: the scenario's
  int frames = 20;
  std::string out;       // default: runs/<timestamp>
  int image_width = 0;   // 0: the scenario's
  uint64_t seed = 0;     // 0: the scenario's
  bool realtime = false;
  double deadline_ms = 0;
  double eps = 0;
  std::string codec = "fp16";
  std::string backbone = config::name_of(config::kDefaultBackbone);  // a config::BackboneKind name
  std::string transport;  // empty: chosen (choose_transport)
  std::optional<uint32_t> domain;
  std::string security_dir;
  std::string faults, fault_schedule, link_netns;
  std::vector<std::string> ego_args, agent_args, child_args;
  std::string sweep_cars, sweep_eps, sweep_scenario = "scale";
  std::string only, report;
  bool attach = false;
  bool mcap = false;                   // every run's ego records <run>/run.mcap
  std::optional<int> foxglove_ws_port;  // every run's ego serves a live view here (runs take turns)
  replay::DatasetFlags dataset;  // enabled: every run replays this scene (the loader gives its scenario)
};

// Adds the launcher's flags (with their ACTFORMER_* environment names).
void add_launch_flags(CLI::App& app, LaunchFlags& flags);

struct PlannedRun {
  RunSpec spec;
  RunFolder folder;
};

struct LaunchPlan {
  std::string out;
  std::vector<PlannedRun> runs;      // mode x cars; one run for --only / --attach
  std::vector<PlannedRun> eps_runs;  // the eps sweep
};

using ScenarioLoader = std::function<Result<config::Scenario>(const std::string&)>;

// The plan; an error names the flag. `load` reads a scenario by name or
// path; with --dataset it gives the scene's scenario (replay::DatasetScene),
// and flags that change the scene (--cars, --image-size, --seed, --sweep-cars,
// --backbone sim) are refused.
Result<LaunchPlan> plan_launch(const LaunchFlags& flags, const ScenarioLoader& load);

// The transport the run needs: --transport if given; else UDP when a run
// injects transport faults, cuts the network, runs in link namespaces or is
// secure (secure runs over shared memory did not always match every
// participant: README, DDS-Security); else the environment's.
pubsub::TransportConfig::Kind choose_transport(const LaunchFlags& flags, bool cuts_network, pubsub::TransportConfig::Kind from_env);

}  // namespace actformer::launcher
