// actformer_launch: the main job. Runs the world, the ego and N - 1 agents on
// localhost for each mode, shows progress, and prints AP and bytes per frame
// against the baselines. With no arguments: the default intersection, 5 cars,
// the four modes, 20 lockstep frames each.
//
//   actformer_launch
//   actformer_launch --modes active,all_hit --cars 3 --frames 50 --out runs/x
//   actformer_launch --sweep-cars 1,2,3,4,5 --out runs/sweep   (CSV + Markdown tables)
//   actformer_launch --modes active --faults drop=0.1,delay_ms=20 --fault-schedule "restart agent_2@frame=8"
//   actformer_launch --modes active --only agent_auto   (one host of a compose scenario; see docker/)
//   actformer_launch --modes active --attach            (that scenario's conductor)
//   actformer_launch --report runs/x                    (the tables of the runs in a folder)
//
// The run's settings also come from ACTFORMER_SCENARIO, ACTFORMER_MODES,
// ACTFORMER_CARS, ACTFORMER_FRAMES, ACTFORMER_IMAGE_SIZE, ACTFORMER_OUT and
// ACTFORMER_FAULT_SCHEDULE, so every host of a compose scenario agrees.

#include <algorithm>
#include <atomic>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "sim_harness/launcher/attached_run.h"
#include "sim_harness/launcher/launcher.h"
#include "sim_harness/launcher/sweep_report.h"
#include "sim_harness/scenarios/builtin_scenarios.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, ',');) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

std::string timestamp() {
  char buffer[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(buffer, sizeof buffer, "%Y%m%d-%H%M%S", std::localtime(&now));
  return buffer;
}

int print_report(const std::string& dir) {
  auto runs = actformer::launcher::read_run_summaries(dir);
  if (!runs.is_ok()) {
    spdlog::error("--report: {}", runs.status().message());
    return 2;
  }
  if (runs->empty()) {
    spdlog::error("--report: no <cars>cars_<mode>/summary.json under {}", dir);
    return 2;
  }
  actformer::launcher::write_reports(dir, *runs);
  std::printf("%s", actformer::launcher::summary_table(*runs).c_str());
  return 0;
}

// One process of a run whose processes are hosts of their own.
int run_only(actformer::launcher::RunSpec spec, const std::string& name) {
  spec.observer = actformer::launcher::kConductor;
  const actformer::Status s = actformer::launcher::exec_child(spec, name);
  spdlog::error("--only {}: {}", name, s.message());
  return 2;
}

// The conductor of such a run: progress, then its summary and table.
int conduct(const actformer::launcher::RunSpec& spec) {
  auto summary = actformer::launcher::observe(spec, g_stop);
  if (g_stop) return 130;
  if (!summary.is_ok()) {
    spdlog::error("{}: {}", spec.mode, summary.status().message());
    return 1;
  }
  std::printf("%s", actformer::launcher::summary_table({*summary}).c_str());
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace actformer;
  CLI::App app{"Run ActFormer-DDS end to end on localhost and compare the modes"};
  std::string scenario_name = sim::kDefaultScenario, modes = "single,all_hit,active,feature_map", out, transport = "shm";
  std::string sweep_cars, sweep_eps, scale_scenario = "scale";
  uint64_t seed = 0;
  int cars = 0, frames = 20, image_width = 0;
  bool realtime = false;
  launcher::RunSpec spec;
  auto env = pubsub::TransportConfig::from_env();
  if (!env.is_ok()) {
    spdlog::error("{}", env.status().message());
    return 2;
  }
  spec.transport = *env;
  // A run of its own: a domain nobody else on the host is likely to use, unless told.
  if (std::getenv("ACTFORMER_DOMAIN") == nullptr) spec.transport.domain_id = 50 + static_cast<uint32_t>(getpid() % 150);
  transport = pubsub::transport_kind_name(spec.transport.kind);
  app.add_option("--scenario", scenario_name, "built-in name or .pbtxt path")->envname("ACTFORMER_SCENARIO");
  app.add_option("--modes", modes, "comma-separated: single, all_hit, active, feature_map")->envname("ACTFORMER_MODES");
  app.add_option("--cars", cars, "connected vehicles, ego included (default: the scenario's)")->check(CLI::Range(1, 64))->envname("ACTFORMER_CARS");
  app.add_option("--frames", frames, "frames per run")->check(CLI::Range(1, 1000000))->envname("ACTFORMER_FRAMES");
  app.add_option("--out", out, "run folder (default: runs/<timestamp>)")->envname("ACTFORMER_OUT");
  app.add_option("--image-size", image_width, "camera image width; height follows the 16:9 rig aspect (default: the scenario's)")
      ->check(CLI::Range(32, 4096))->envname("ACTFORMER_IMAGE_SIZE");
  std::string only, report;
  bool attach = false;
  app.add_option("--only", only, "run just this process of the run in the foreground: world, ego, agent_K or agent_auto (one host of a compose scenario)");
  app.add_flag("--attach", attach, "start no process: watch a run whose processes are hosts of their own, then summarize it");
  app.add_option("--report", report, "write and print the tables of the runs already in this folder, then exit");
  app.add_flag("--realtime", realtime, "real-time world at the scenario rate instead of lockstep");
  double deadline_ms = 0;
  app.add_option("--deadline-ms", deadline_ms, "the ego's pose and response deadlines (default: 2000 lockstep, 100/80 real time)")
      ->check(CLI::PositiveNumber);
  app.add_option("--eps", spec.eps, "selection threshold (default: the selector's own: trained with the weights, or 0.01)");
  app.add_option("--seed", seed, "the world's seed (default: the scenario's)")->envname("ACTFORMER_SEED");
  app.add_option("--codec", spec.codec, "fp32, fp16, int8 or projected (needs a feature model with a projection: --child-arg/--ego-arg --model)")
      ->check(CLI::IsMember({"fp32", "fp16", "int8", "projected"}));
  app.add_option("--ego-arg", spec.ego_args, "an extra argument for actformer_ego (repeatable), e.g. --ego-arg=--reliable-range-m=20");
  app.add_option("--agent-arg", spec.agent_args, "an extra argument for every actformer_agent (repeatable), e.g. --agent-arg=--pose-noise-m=0.4");
  std::vector<std::string> child_args;
  app.add_option("--child-arg", child_args, "NAME=ARG: an extra argument for one child, e.g. --child-arg agent_2=--answer-delay-frames=2");
  std::string faults, fault_schedule;
  app.add_option("--faults", faults, "transport faults for the children, e.g. drop=0.1,delay_ms=20,seed=7,peer=agent_2");
  app.add_option("--fault-schedule", fault_schedule, "process faults, e.g. \"kill agent_2@frame=10; restart agent_2@t=8\"")
      ->envname("ACTFORMER_FAULT_SCHEDULE");
  app.add_option("--link-netns", spec.link_netns, "run agent K in namespace PREFIX_aK, the rest in PREFIX_ego (made by scripts/v2x-links; UDP)");
  auto* transport_option = app.add_option("--transport", transport, "shm or udp (default: udp with --faults or --link-netns, else shm)")
                               ->check(CLI::IsMember({"shm", "udp"}));
  app.add_option("--domain", spec.transport.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--security", spec.transport.security_dir,
                 "DDS-Security for every process with this folder of scripts/make-certs (default: $ACTFORMER_SECURITY; implies udp)");
  app.add_option("--sweep-cars", sweep_cars, "run every mode for each of these car counts, write sweep.csv and tables.md");
  app.add_option("--sweep-eps", sweep_eps, "also run active mode for each of these eps (at --cars), write eps_sweep.csv");
  app.add_option("--sweep-scenario", scale_scenario, "scenario for sweep points above the main scenario's spawns (default: scale)");
  CLI11_PARSE(app, argc, argv);
  if (!report.empty()) return print_report(report);

  auto scenario = sim::load_scenario(scenario_name);
  if (!scenario.is_ok()) {
    spdlog::error("{}", scenario.status().message());
    return 2;
  }
  if (!faults.empty()) {
    auto parsed = pubsub::FaultSpec::parse(faults);
    if (!parsed.is_ok()) {
      spdlog::error("--faults: {}", parsed.status().message());
      return 2;
    }
    spec.transport.faults = *parsed;
  }
  auto schedule = launcher::parse_fault_schedule(fault_schedule);
  if (!schedule.is_ok()) {
    spdlog::error("--fault-schedule: {}", schedule.status().message());
    return 2;
  }
  spec.process_faults = *schedule;
  const bool partitions = std::any_of(schedule->begin(), schedule->end(), [](const launcher::ProcessFault& f) { return f.cuts_network(); });
  // Secure runs over shared memory did not always match every participant here (README, DDS-Security).
  const bool secure = !spec.transport.security_dir.empty();
  if ((!faults.empty() || partitions || !spec.link_netns.empty() || secure) && transport_option->count() == 0) transport = "udp";
  if (secure) spec.transport.security_dir = std::filesystem::absolute(spec.transport.security_dir).lexically_normal().string();
  for (const std::string& item : child_args) {
    const std::size_t equals = item.find('=');
    if (equals == std::string::npos || equals == 0) {
      spdlog::error("--child-arg '{}' is not NAME=ARG", item);
      return 2;
    }
    spec.child_args[item.substr(0, equals)].push_back(item.substr(equals + 1));
  }
  auto prepare = [&](config::Scenario& s) {
    s.set_frames(frames);
    if (seed > 0) s.set_seed(seed);
    if (image_width > 0) {
      s.mutable_rig()->set_image_height(image_width * s.rig().image_height() / s.rig().image_width());
      s.mutable_rig()->set_image_width(image_width);
    }
  };
  prepare(*scenario);
  spec.transport.kind = *pubsub::TransportConfig::parse_kind(transport);
  spec.lockstep = !realtime;
  spec.pose_deadline_ms = spec.frame_deadline_ms = deadline_ms;
  spec.bin_dir = launcher::default_bin_dir();
  if (out.empty() && (!only.empty() || attach)) {
    spdlog::error("--only and --attach need --out (or ACTFORMER_OUT): the run folder every host of the run shares");
    return 2;
  }
  if (out.empty()) out = "runs/" + timestamp();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  std::vector<int> car_counts = {cars > 0 ? cars : scenario->connected().count()};
  if (!sweep_cars.empty()) {
    car_counts.clear();
    for (const std::string& c : split(sweep_cars)) car_counts.push_back(std::stoi(c));
  }
  if (!only.empty() || attach) {
    if (car_counts.size() != 1 || split(modes).size() != 1 || !sweep_eps.empty()) {
      spdlog::error("--only and --attach take one mode and one car count, no sweeps");
      return 2;
    }
    spec.mode = modes;
    spec.scenario = launcher::with_cars(*scenario, car_counts.front());
    spec.out_dir = out + "/" + std::to_string(car_counts.front()) + "cars_" + modes;
    return only.empty() ? conduct(spec) : run_only(spec, only);
  }
  std::vector<nlohmann::json> summaries;
  for (int n : car_counts) {
    config::Scenario base = *scenario;
    if (n > base.connected().count() && !sweep_cars.empty()) {
      auto scale = sim::load_scenario(scale_scenario);
      if (!scale.is_ok()) {
        spdlog::error("{}", scale.status().message());
        return 2;
      }
      base = *scale;
      prepare(base);
    }
    for (const std::string& mode : split(modes)) {
      if (n == 1 && (mode == "all_hit" || mode == "feature_map")) continue;  // one car: nobody to ask
      spec.mode = mode;
      spec.scenario = launcher::with_cars(base, n);
      spec.out_dir = out + "/" + std::to_string(n) + "cars_" + mode;
      auto summary = launcher::run(spec, g_stop);
      if (g_stop) return 130;
      if (!summary.is_ok()) {
        spdlog::error("{} with {} cars: {}", mode, n, summary.status().message());
        return 1;
      }
      (*summary)["scenario"] = spec.scenario.name();
      summaries.push_back(*summary);
      if (g_stop) return 130;
    }
  }
  std::vector<nlohmann::json> eps_runs;
  for (const std::string& eps : split(sweep_eps)) {
    spec.mode = "active";
    spec.eps = std::stod(eps);
    spec.scenario = launcher::with_cars(*scenario, car_counts.front());
    spec.out_dir = out + "/eps_" + eps;
    auto summary = launcher::run(spec, g_stop);
    if (g_stop) return 130;
    if (!summary.is_ok()) {
      spdlog::error("eps {}: {}", eps, summary.status().message());
      return 1;
    }
    (*summary)["eps"] = spec.eps;
    eps_runs.push_back(*summary);
    if (g_stop) return 130;
  }
  if (!eps_runs.empty()) launcher::write_eps_sweep(out, eps_runs);
  launcher::write_reports(out, summaries);
  std::printf("%s", launcher::summary_table(summaries).c_str());
  std::printf("run folder: %s (summary.json, per-run records, logs and PNGs)\n", std::filesystem::absolute(out).c_str());
  return 0;
}
