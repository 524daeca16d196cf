#include "sim_harness/launcher/launcher.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <fstream>
#include <condition_variable>
#include <mutex>
#include <set>
#include <thread>

#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include "common/accounting/traffic_report.h"
#include "common/config/record_io.h"
#include "common/process/child_process.h"
#include "common/pubsub/dds/dds_bus.h"
#include "common/pubsub/messages.h"
#include "sim_harness/launcher/child_set.h"
#include "sim_harness/launcher/run_summary.h"

namespace actformer::launcher {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

std::string find_binary(const std::string& bin_dir, const std::string& name) {
  for (const fs::path& candidate : {fs::path(bin_dir) / name, fs::path(bin_dir) / ".." / "agent" / name,
                                    fs::path(bin_dir) / ".." / "ego" / name, fs::path(bin_dir) / ".." / "sim_harness" / name}) {
    if (fs::exists(candidate)) return fs::canonical(candidate).string();
  }
  return (fs::path(bin_dir) / name).string();
}

// The addresses scripts/v2x-links assigns: the ego's namespace (a bridge)
// and agent K's.
std::string ego_side_address(int) { return "10.77.0.1"; }
std::string agent_side_address(int k) { return "10.77.0." + std::to_string(k + 1); }

std::string find_ip_tool() {
  for (const char* path : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"}) {
    if (fs::exists(path)) return path;
  }
  return "ip";
}

// Fires the scheduled faults that are due, logging each to fault_events.jsonl.
class FaultRunner {
 public:
  FaultRunner(const std::vector<ProcessFault>& schedule, const std::string& out_dir)
      : pending_(schedule), log_(out_dir + "/fault_events.jsonl") {
    nlohmann::json planned = nlohmann::json::array();
    for (const ProcessFault& f : schedule) planned.push_back(f.to_json());
    if (!schedule.empty()) std::ofstream(out_dir + "/fault_schedule.json") << planned.dump(2) << "\n";
  }

  // The error of a fault that could not be applied, or "". One event per
  // target per call: when progress jumped past two events of one target
  // (partition, then heal), the second waits for the next call.
  std::string fire_due(ChildSet& children, uint64_t frames_done, double elapsed_s) {
    std::set<std::string> acted_on;
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (!it->due(frames_done, elapsed_s) || !acted_on.insert(it->target).second) {
        ++it;
        continue;
      }
      int pid = -1;
      if (Status s = children.apply(*it, &pid); !s.is_ok()) return s.message();
      nlohmann::json event = it->to_json();
      event["frames_done"] = frames_done;
      event["elapsed_s"] = elapsed_s;
      event["wall_time_ns"] = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                  std::chrono::system_clock::now().time_since_epoch()).count();
      event["pid"] = pid;
      spdlog::info("launcher: fault {} {} at {:.2f} s, frame {}", action_name(it->action), it->target, elapsed_s, frames_done);
      log_ << event.dump() << std::endl;
      events_.push_back(event);
      it = pending_.erase(it);
    }
    return "";
  }
  const nlohmann::json& events() const { return events_; }

 private:
  std::vector<ProcessFault> pending_;
  std::ofstream log_;
  nlohmann::json events_ = nlohmann::json::array();
};

}  // namespace

std::string default_bin_dir() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  return error ? "." : self.parent_path().string();
}

config::Scenario with_cars(config::Scenario scenario, int cars) {
  scenario.mutable_connected()->set_count(cars);
  while (scenario.connected().spawn_size() > cars) scenario.mutable_connected()->mutable_spawn()->RemoveLast();
  return scenario;
}

namespace {

struct Command {
  std::string name;
  std::vector<std::string> args;
};

// The transport faults of one child: the run's, where they apply to it, and
// the partition signals when the schedule partitions it.
pubsub::FaultSpec faults_of(const RunSpec& spec, const std::string& child) {
  const std::string node = child == "ego" ? "ego_0" : child;
  pubsub::FaultSpec faults = spec.transport.faults.applies_to(node) ? spec.transport.faults : pubsub::FaultSpec{};
  faults.peers.clear();
  for (const ProcessFault& f : spec.process_faults) {
    if (f.target == child && f.cuts_network()) faults.signals = true;
  }
  return faults;
}

// Every child's command line, agents first, then the ego, then the world
// (which waits for the others' readers before its first frame).
std::vector<Command> child_commands(const RunSpec& spec, const std::string& scenario_path) {
  const int cars = spec.scenario.connected().count();
  const int agents = spec.mode == "single" ? 0 : cars - 1;  // single: the partners drive but nobody asks them
  const std::string pose_deadline = std::to_string(spec.pose_deadline_ms > 0 ? spec.pose_deadline_ms : spec.lockstep ? 2000 : 100);
  const std::string frame_deadline = std::to_string(spec.frame_deadline_ms > 0 ? spec.frame_deadline_ms : spec.lockstep ? 2000 : 80);
  std::vector<std::string> common = {"--scenario", scenario_path, "--domain", std::to_string(spec.transport.domain_id),
                                     "--transport", pubsub::transport_kind_name(spec.transport.kind)};
  std::vector<Command> commands;
  for (int k = 1; k <= agents; ++k) {
    std::vector<std::string> args = {find_binary(spec.bin_dir, "actformer_agent"), "--id", std::to_string(k)};
    args.insert(args.end(), spec.agent_args.begin(), spec.agent_args.end());
    commands.push_back({"agent_" + std::to_string(k), args});
  }
  std::vector<std::string> ego = {find_binary(spec.bin_dir, "actformer_ego"), "--mode", spec.mode, "--eps", std::to_string(spec.eps),
                                  "--codec", spec.codec, "--pose-deadline-ms", pose_deadline, "--frame-deadline-ms", frame_deadline,
                                  "--records", spec.out_dir + "/records.pb", "--pictures", spec.out_dir + "/png",
                                  "--picture-every", std::to_string(spec.picture_every), "--stats", spec.out_dir + "/ego_stats.json",
                                  "--idle-exit", "60"};
  ego.insert(ego.end(), spec.ego_args.begin(), spec.ego_args.end());
  commands.push_back({"ego", ego});
  std::string expected = "ego_0";
  for (int k = 1; k <= agents; ++k) expected += ",agent_" + std::to_string(k);
  std::vector<std::string> world = {find_binary(spec.bin_dir, "actformer_world"), "--wait-for", expected, "--start-timeout", "60"};
  if (spec.lockstep) world.insert(world.end(), {"--lockstep", "--lockstep-timeout", std::to_string(ChildSet::kLockstepTimeoutS)});
  commands.push_back({"world", world});

  std::vector<std::string> ego_side_peers = {"127.0.0.1"};
  for (int k = 1; k <= agents; ++k) ego_side_peers.push_back(agent_side_address(k));
  for (Command& c : commands) {
    c.args.insert(c.args.begin() + 1, common.begin(), common.end());
    if (const pubsub::FaultSpec faults = faults_of(spec, c.name); faults.any()) c.args.insert(c.args.end(), {"--faults", faults.to_string()});
    c.args.insert(c.args.end(), {"--traffic-json", spec.out_dir + "/" + c.name + ".traffic.json"});
    if (auto extra = spec.child_args.find(c.name); extra != spec.child_args.end()) {
      c.args.insert(c.args.end(), extra->second.begin(), extra->second.end());
    }
    if (spec.link_netns.empty()) continue;
    const bool agent = c.name.rfind("agent_", 0) == 0;
    const std::string k = agent ? c.name.substr(6) : "";
    c.args.push_back("--peers");
    if (agent) c.args.push_back(ego_side_address(std::stoi(k)));
    else c.args.insert(c.args.end(), ego_side_peers.begin(), ego_side_peers.end());
    c.args.insert(c.args.begin(), {find_ip_tool(), "netns", "exec", spec.link_netns + (agent ? "_a" + k : "_ego")});
  }
  return commands;
}

void show_progress(const RunSpec& spec, uint64_t done, double elapsed, bool tty) {
  const int frames = spec.scenario.frames();
  const double fps = done / std::max(elapsed, 1e-3);
  std::fprintf(stderr, "%s[%-11s %2d cars] frame %4llu/%d  %5.1f fps  ETA %5.0f s%s", tty ? "\r" : "", spec.mode.c_str(),
               spec.scenario.connected().count(), static_cast<unsigned long long>(done), frames, fps,
               fps > 0 && done < static_cast<uint64_t>(frames) ? (frames - done) / fps : 0.0, tty ? " " : "\n");
}

}  // namespace

Result<nlohmann::json> run(const RunSpec& spec, const std::atomic<bool>& stop) {
  if (Status s = spec.transport.validate(); !s.is_ok()) return s;
  if (!spec.link_netns.empty() && spec.transport.kind != pubsub::TransportConfig::Kind::kUdp) {
    return Status::invalid_argument("network-namespace links need the UDP transport");
  }
  fs::create_directories(spec.out_dir);
  const std::string scenario_path = spec.out_dir + "/scenario.pbtxt";
  {
    std::string text;
    google::protobuf::TextFormat::PrintToString(spec.scenario, &text);
    std::ofstream(scenario_path) << text;
  }
  const int frames = spec.scenario.frames();

  // Watch progress on FrameDone; the launcher's own traffic is never faulted.
  pubsub::TransportConfig watch_transport = spec.transport;
  watch_transport.faults = {};
  auto bus = pubsub::DdsBus::create("launcher", watch_transport);
  if (!bus.is_ok()) return bus.status();
  std::atomic<uint64_t> done{0};
  std::mutex done_mutex;
  std::condition_variable done_changed;  // wakes the watch loop at once, so frame-triggered faults fire on time
  auto progress = (*bus)->subscribe(pubsub::topics::kFrameDone, [&](const msg::FrameDone&, const pubsub::SampleInfo&) {
    ++done;
    done_changed.notify_all();
  });
  if (!progress.is_ok()) return progress.status();

  ChildSet children(spec.out_dir);
  for (const Command& command : child_commands(spec, scenario_path)) {
    if (Status s = children.start(command.name, command.args); !s.is_ok()) return s;
  }
  FaultRunner faults(spec.process_faults, spec.out_dir);

  const auto t0 = Clock::now();
  std::string failure;
  const bool tty = isatty(fileno(stderr));
  uint64_t shown = ~0ull;
  bool world_done = false;
  while (failure.empty()) {
    {
      std::unique_lock lock(done_mutex);
      const uint64_t seen = done;
      done_changed.wait_for(lock, std::chrono::milliseconds(100), [&] { return done != seen; });
    }
    if (stop) {
      failure = "interrupted";
      break;
    }
    const uint64_t now_done = done;
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    if (now_done != shown && (tty || now_done % 10 == 0 || now_done == static_cast<uint64_t>(frames))) {
      shown = now_done;
      show_progress(spec, now_done, elapsed, tty);
    }
    failure = faults.fire_due(children, now_done, elapsed);
    if (!failure.empty()) break;
    // The world first: the others may end just before it does.
    if (!world_done && children.exit_code("world") == 0) world_done = true;
    failure = children.check(world_done, now_done >= static_cast<uint64_t>(frames));
    if (world_done && children.exit_code("ego") == 0) break;
  }
  if (tty) std::fprintf(stderr, "\n");
  children.stop_all();
  (void)accounting::write_traffic_json((*bus)->meter(), "launcher", spec.out_dir + "/launcher.traffic.json");
  if (!failure.empty()) return Status::io(failure);

  auto records = config::read_records(spec.out_dir + "/records.pb");
  if (!records.is_ok()) return records.status();
  nlohmann::json stats;
  std::ifstream in(spec.out_dir + "/ego_stats.json");
  if (in) stats = nlohmann::json::parse(in, nullptr, false);
  nlohmann::json summary = summarize(*records, stats.is_discarded() ? nlohmann::json::object() : stats, frames);
  summary["wall_s"] = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!spec.process_faults.empty()) summary["process_faults"] = faults.events();
  if (spec.transport.faults.any()) summary["transport_faults"] = spec.transport.faults.to_string();
  std::ofstream(spec.out_dir + "/summary.json") << summary.dump(2) << "\n";
  return summary;
}

}  // namespace actformer::launcher
