#include "sim_harness/launcher/launch_plan.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <sstream>

#include "common/codec/codec_names.h"
#include "common/config/name_check.h"
#include "common/core/comma_list.h"
#include "common/config/vocabulary.h"
#include "sim_harness/launcher/vehicle_roles.h"
#include "sim_harness/scenarios/builtin_scenarios.h"

namespace actformer::launcher {
namespace {

Result<std::vector<config::RunMode>> parse_modes(const std::string& text) {
  std::vector<config::RunMode> modes;
  for (const std::string& name : split_comma_list(text)) {
    auto mode = config::parse_run_mode(name);
    if (!mode.is_ok()) return mode.status();
    modes.push_back(*mode);
  }
  if (modes.empty()) return Status::invalid_argument("no mode given");
  return modes;
}

// Comma-separated numbers, each checked by `valid`.
template <class T>
Result<std::vector<T>> parse_numbers(const std::string& text, bool (*valid)(T), const char* what) {
  std::vector<T> values;
  for (const std::string& item : split_comma_list(text)) {
    std::istringstream in(item);
    T value{};
    if (!(in >> value) || !in.eof() || !valid(value)) return Status::invalid_argument(std::string(what) + ", got '" + item + "'");
    values.push_back(value);
  }
  return values;
}
bool valid_cars(int n) { return n >= 1 && n <= 64; }
bool valid_eps(double e) { return e > 0 && e < 1; }

std::string timestamp() {
  char buffer[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(buffer, sizeof buffer, "%Y%m%d-%H%M%S", std::localtime(&now));
  return buffer;
}

void prepare(config::Scenario& s, const LaunchFlags& flags) {
  s.set_frames(flags.dataset.enabled() ? std::min(flags.frames, s.frames()) : flags.frames);
  if (flags.seed > 0) s.set_seed(flags.seed);
  if (flags.image_width > 0) {
    s.mutable_rig()->set_image_height(flags.image_width * s.rig().image_height() / s.rig().image_width());
    s.mutable_rig()->set_image_width(flags.image_width);
  }
}

Status add_child_args(const std::vector<std::string>& items, RunSpec& spec) {
  for (const std::string& item : items) {
    const std::size_t equals = item.find('=');
    if (equals == std::string::npos || equals == 0) return Status::invalid_argument("--child-arg '" + item + "' is not NAME=ARG");
    spec.child_args[item.substr(0, equals)].push_back(item.substr(equals + 1));
  }
  return Status::ok();
}

// A recorded scene is what it is: the flags that would change it are refused.
Status check_dataset_flags(const LaunchFlags& flags, const config::Scenario& scene) {
  if (!flags.dataset.enabled()) return Status::ok();
  if (auto backbone = config::parse_backbone_kind(flags.backbone); backbone.is_ok() && *backbone == config::BACKBONE_SIM) {
    return Status::invalid_argument("--dataset needs an image backbone (--backbone net or onnx): sim builds features from the simulator's "
                                    "ground truth, which a recording does not have");
  }
  const auto refuse = [](const std::string& flag) { return Status::invalid_argument(flag + " does not apply to --dataset: the recorded scene fixes it"); };
  if (flags.cars > 0 && flags.cars != scene.connected().count()) {
    return Status::invalid_argument("--cars " + std::to_string(flags.cars) + ": the scene has " + std::to_string(scene.connected().count()) + " vehicles");
  }
  if (flags.image_width > 0) return refuse("--image-size");
  if (flags.seed > 0) return refuse("--seed");
  if (!flags.sweep_cars.empty()) return refuse("--sweep-cars");
  return Status::ok();
}

std::vector<std::string> dataset_args(replay::DatasetFlags dataset) {
  if (!dataset.enabled()) return {};
  dataset.dir = std::filesystem::absolute(dataset.dir).lexically_normal().string();
  return dataset.to_args();
}

// Everything every run shares: transport, faults, deadlines, pass-through arguments.
Result<RunSpec> base_spec(const LaunchFlags& flags) {
  RunSpec spec;
  auto env = pubsub::TransportConfig::from_env();
  if (!env.is_ok()) return env.status();
  spec.transport = *env;
  // A run of its own: a domain nobody else on the host is likely to use, unless told.
  if (std::getenv("ACTFORMER_DOMAIN") == nullptr) spec.transport.domain_id = 50 + static_cast<uint32_t>(getpid() % 150);
  if (flags.domain) spec.transport.domain_id = *flags.domain;
  if (!flags.security_dir.empty()) spec.transport.security_dir = flags.security_dir;
  if (!flags.faults.empty()) {
    auto faults = pubsub::FaultSpec::parse(flags.faults);
    if (!faults.is_ok()) return Status::invalid_argument("--faults: " + faults.status().message());
    spec.transport.faults = *faults;
  }
  auto schedule = parse_fault_schedule(flags.fault_schedule);
  if (!schedule.is_ok()) return Status::invalid_argument("--fault-schedule: " + schedule.status().message());
  spec.process_faults = *schedule;
  const bool cuts = std::any_of(schedule->begin(), schedule->end(), [](const ProcessFault& f) { return f.cuts_network(); });
  spec.transport.kind = choose_transport(flags, cuts, env->kind);
  if (!spec.transport.security_dir.empty()) {
    spec.transport.security_dir = std::filesystem::absolute(spec.transport.security_dir).lexically_normal().string();
  }
  auto codec = codec::parse_codec(flags.codec);
  if (!codec.is_ok()) return codec.status();
  spec.codec = *codec;
  auto backbone = config::parse_backbone_kind(flags.backbone);
  if (!backbone.is_ok()) return backbone.status();
  spec.backbone = *backbone;
  spec.eps = flags.eps;
  spec.lockstep = !flags.realtime;
  spec.pose_deadline_ms = spec.frame_deadline_ms = flags.deadline_ms;
  spec.ego_args = flags.ego_args;
  spec.agent_args = flags.agent_args;
  spec.link_netns = flags.link_netns;
  spec.separate_roles = flags.separate_roles;
  spec.mcap = flags.mcap;
  spec.foxglove_ws_port = flags.foxglove_ws_port;
  spec.bin_dir = default_bin_dir();
  spec.dataset_args = dataset_args(flags.dataset);
  if (Status s = add_child_args(flags.child_args, spec); !s.is_ok()) return s;
  return spec;
}

Result<PlannedRun> planned(RunSpec spec, const config::Scenario& scenario, const std::string& out, RunFolder folder, const std::string& egos) {
  spec.mode = folder.mode;
  spec.scenario = with_cars(scenario, folder.cars);
  auto ego_ids = parse_egos(egos, folder.cars);
  if (!ego_ids.is_ok()) return ego_ids.status();
  spec.egos = std::move(ego_ids).value();
  if (folder.eps) spec.eps = *folder.eps;
  spec.out_dir = out + "/" + run_folder_name(folder);
  return PlannedRun{std::move(spec), folder};
}

}  // namespace

pubsub::TransportConfig::Kind choose_transport(const LaunchFlags& flags, bool cuts_network, pubsub::TransportConfig::Kind from_env) {
  if (!flags.transport.empty()) {
    return flags.transport == "udp" ? pubsub::TransportConfig::Kind::kUdp : pubsub::TransportConfig::Kind::kSharedMemory;
  }
  const bool secure = !flags.security_dir.empty() || std::getenv("ACTFORMER_SECURITY") != nullptr;
  if (!flags.faults.empty() || cuts_network || !flags.link_netns.empty() || secure) return pubsub::TransportConfig::Kind::kUdp;
  return from_env;
}

void add_launch_flags(CLI::App& app, LaunchFlags& f) {
  f.scenario = sim::kDefaultScenario;
  app.add_option("--scenario", f.scenario, "built-in name or .pbtxt path")->envname("ACTFORMER_SCENARIO");
  app.add_option("--modes", f.modes, "comma-separated: " + config::run_mode_names())
      ->check(config::name_check(parse_modes))->envname("ACTFORMER_MODES");
  auto* egos = app.add_option("--egos", f.egos, "which vehicles run an ego: all, none or ids like 0,2 (default 0); a vehicle that is an ego and is "
                              "asked by another runs as one process, actformer_vehicle")
                   ->envname("ACTFORMER_EGOS");
  app.add_option("--ego", f.egos, "the one vehicle that runs an ego (--egos K)")->excludes(egos);
  replay::add_dataset_flags(app, f.dataset);
  app.add_flag("--separate-roles", f.separate_roles, "run a vehicle that is ego and agent as two processes (the baseline actformer_vehicle saves)");
  app.add_option("--cars", f.cars, "connected vehicles, ego included (default: the scenario's)")->check(CLI::Range(1, 64))->envname("ACTFORMER_CARS");
  app.add_option("--frames", f.frames, "frames per run")->check(CLI::Range(1, 1000000))->envname("ACTFORMER_FRAMES");
  app.add_option("--out", f.out, "run folder (default: runs/<timestamp>)")->envname("ACTFORMER_OUT");
  app.add_option("--image-size", f.image_width, "camera image width; height follows the 16:9 rig aspect (default: the scenario's)")
      ->check(CLI::Range(32, 4096))->envname("ACTFORMER_IMAGE_SIZE");
  app.add_option("--only", f.only, "run just this process of the run in the foreground: world, ego, agent_K or agent_auto (one host of a compose scenario)");
  app.add_flag("--attach", f.attach, "start no process: watch a run whose processes are hosts of their own, then summarize it");
  app.add_option("--report", f.report, "write and print the tables of the runs already in this folder, then exit");
  app.add_flag("--realtime", f.realtime, "real-time world at the scenario rate instead of lockstep");
  app.add_option("--deadline-ms", f.deadline_ms, "the ego's pose and response deadlines (default: 2000 lockstep, 100/80 real time)")
      ->check(CLI::PositiveNumber);
  app.add_option("--eps", f.eps, "selection threshold (default: the selector's own: trained with the weights, or 0.01)")->check(CLI::Range(0.0, 0.999999));
  app.add_option("--seed", f.seed, "the world's seed (default: the scenario's)")->envname("ACTFORMER_SEED");
  app.add_option("--codec", f.codec, codec::codec_names() + " (projected needs a feature model with a projection: --child-arg/--ego-arg --model)")
      ->check(config::name_check(codec::parse_codec));
  app.add_option("--backbone", f.backbone,
                 "every vehicle's backbone: net (the shipped network on the camera images), sim (the simulator's ground-truth oracle) or onnx "
                 "(with --ego-arg/--agent-arg --onnx and --model)")
      ->check(config::name_check(config::parse_backbone_kind))->envname("ACTFORMER_BACKBONE");
  app.add_flag("--mcap", f.mcap, "every run's ego records its channels to <run>/run.mcap, each partner its cameras and poses, merged into it at the end (Foxglove, Lichtblick; docs/RECORDING.md)");
  app.add_option("--foxglove-ws", f.foxglove_ws_port, "serve the ego's channels live on this port, ego i's on PORT + i, and partner K's own cameras on PORT + 100 + K (Foxglove WebSocket, 127.0.0.1; runs take turns)")
      ->check(CLI::Range(1, 65535));
  app.add_option("--ego-arg", f.ego_args, "an extra argument for actformer_ego (repeatable), e.g. --ego-arg=--reliable-range-m=20");
  app.add_option("--agent-arg", f.agent_args, "an extra argument for every actformer_agent (repeatable), e.g. --agent-arg=--pose-noise-m=0.4");
  app.add_option("--child-arg", f.child_args, "NAME=ARG: an extra argument for one child, e.g. --child-arg agent_2=--answer-delay-frames=2");
  app.add_option("--faults", f.faults, "transport faults for the children, e.g. drop=0.1,delay_ms=20,seed=7,peer=agent_2");
  app.add_option("--fault-schedule", f.fault_schedule, "process faults, e.g. \"kill agent_2@frame=10; restart agent_2@t=8\"")
      ->envname("ACTFORMER_FAULT_SCHEDULE");
  app.add_option("--link-netns", f.link_netns, "run agent K in namespace PREFIX_aK, the rest in PREFIX_ego (made by scripts/v2x-links; UDP)");
  app.add_option("--transport", f.transport, "shm or udp (default: udp with --faults, partitions, --link-netns or --security, else shm)")
      ->check(CLI::IsMember({"shm", "udp"}));
  app.add_option("--domain", f.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--security", f.security_dir,
                 "DDS-Security for every process with this folder of scripts/make-certs (default: $ACTFORMER_SECURITY; implies udp)");
  app.add_option("--sweep-cars", f.sweep_cars, "run every mode for each of these car counts, write sweep.csv and tables.md")
      ->check(config::name_check([](const std::string& v) { return parse_numbers<int>(v, valid_cars, "car counts must be 1..64"); }));
  app.add_option("--sweep-eps", f.sweep_eps, "also run active mode for each of these eps (at --cars), write eps_sweep.csv")
      ->check(config::name_check([](const std::string& v) { return parse_numbers<double>(v, valid_eps, "eps must be in (0, 1)"); }));
  app.add_option("--sweep-scenario", f.sweep_scenario, "scenario for sweep points above the main scenario's spawns (default: scale)");
}

Result<LaunchPlan> plan_launch(const LaunchFlags& flags, const ScenarioLoader& load) {
  auto modes = parse_modes(flags.modes);
  auto sweep = parse_numbers<int>(flags.sweep_cars, valid_cars, "--sweep-cars: car counts must be 1..64");
  auto eps_points = parse_numbers<double>(flags.sweep_eps, valid_eps, "--sweep-eps: eps must be in (0, 1)");
  auto scenario = load(flags.scenario);
  auto base = base_spec(flags);
  for (const Status* s : {&modes.status(), &sweep.status(), &eps_points.status(), &scenario.status(), &base.status()}) {
    if (!s->is_ok()) return *s;
  }
  if (Status s = check_dataset_flags(flags, *scenario); !s.is_ok()) return s;
  prepare(*scenario, flags);
  const bool hosts_of_their_own = !flags.only.empty() || flags.attach;
  if (hosts_of_their_own && flags.out.empty()) {
    return Status::invalid_argument("--only and --attach need --out (or ACTFORMER_OUT): the run folder every host of the run shares");
  }
  std::vector<int> car_counts = sweep->empty() ? std::vector<int>{flags.cars > 0 ? flags.cars : scenario->connected().count()} : *sweep;
  if (hosts_of_their_own && (car_counts.size() != 1 || modes->size() != 1 || !eps_points->empty())) {
    return Status::invalid_argument("--only and --attach take one mode and one car count, no sweeps");
  }
  LaunchPlan plan;
  plan.out = flags.out.empty() ? "runs/" + timestamp() : flags.out;
  for (int n : car_counts) {
    config::Scenario scene = *scenario;
    if (n > scene.connected().count() && !sweep->empty()) {
      auto scale = load(flags.sweep_scenario);
      if (!scale.is_ok()) return Status::invalid_argument("--sweep-scenario: " + scale.status().message());
      scene = *scale;
      prepare(scene, flags);
    }
    for (config::RunMode mode : *modes) {
      const bool nobody_to_ask = n == 1 && (mode == config::MODE_ALL_HIT || mode == config::MODE_FEATURE_MAP);
      if (nobody_to_ask && !hosts_of_their_own) continue;
      auto run = planned(*base, scene, plan.out, {n, mode, std::nullopt}, flags.egos);
      if (!run.is_ok()) return run.status();
      plan.runs.push_back(std::move(run).value());
    }
  }
  for (double eps : *eps_points) {
    auto run = planned(*base, *scenario, plan.out, {car_counts.front(), config::MODE_ACTIVE, eps}, flags.egos);
    if (!run.is_ok()) return run.status();
    plan.eps_runs.push_back(std::move(run).value());
  }
  return plan;
}

}  // namespace actformer::launcher
