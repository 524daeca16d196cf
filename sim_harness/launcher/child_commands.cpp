#include "sim_harness/launcher/child_commands.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include <google/protobuf/text_format.h>

#include "common/codec/codec_names.h"
#include "common/config/vocabulary.h"
#include "common/core/comma_list.h"
#include "common/core/whole_file.h"
#include "common/pubsub/messages.h"
#include "sim_harness/launcher/child_set.h"
#include "sim_harness/launcher/recording_merge.h"
#include "sim_harness/launcher/vehicle_roles.h"

namespace actformer::launcher {
namespace fs = std::filesystem;
namespace {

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

// The transport faults of the child whose node is `node`: the run's, where
// they apply to it, and the partition signals when the schedule partitions it.
pubsub::FaultSpec faults_of(const RunSpec& spec, const std::string& child, const std::string& node) {
  pubsub::FaultSpec faults = spec.transport.faults.applies_to(node) ? spec.transport.faults : pubsub::FaultSpec{};
  faults.peers.clear();
  for (const ProcessFault& f : spec.process_faults) {
    if (f.target == child && f.cuts_network()) faults.signals = true;
  }
  return faults;
}

// True when the claim at `path` ("host pid") is this host's and its
// process is gone or is this very process: a restarted container (same
// host name, a fresh process table) gets its id back; another live process
// on the same host (several agents on localhost) keeps its own.
bool reclaimable(const fs::path& path, const std::string& host) {
  std::ifstream in(path);
  std::string claimed_host;
  long pid = 0;
  if (!(in >> claimed_host >> pid) || claimed_host != host) return false;
  if (pid == static_cast<long>(getpid())) return true;
  return pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH);
}

// Runs the child in its network namespace with its unicast peers.
void place_in_netns(const RunSpec& spec, Command& c, int agents) {
  const bool agent = c.name.rfind("agent_", 0) == 0;
  const std::string k = agent ? c.name.substr(6) : "";
  c.args.push_back("--peers");
  if (agent) {
    c.args.push_back(ego_side_address(std::stoi(k)));
  } else {
    c.args.push_back("127.0.0.1");
    for (int j = 1; j <= agents; ++j) c.args.push_back(agent_side_address(j));
  }
  c.args.insert(c.args.begin(), {find_ip_tool(), "netns", "exec", spec.link_netns + (agent ? "_a" + k : "_ego")});
}

std::vector<VehicleRole> roles_of(const RunSpec& spec) { return vehicle_roles(spec.scenario.connected().count(), spec.egos, spec.mode); }

// What an ego (alone or in a vehicle process) is told: mode, codec, deadlines, its files.
std::vector<std::string> ego_arguments(const RunSpec& spec, uint32_t ego_id, std::size_t ego_index) {
  const std::string pose_deadline = std::to_string(spec.pose_deadline_ms > 0 ? spec.pose_deadline_ms : spec.lockstep ? 2000 : 100);
  const std::string frame_deadline = std::to_string(spec.frame_deadline_ms > 0 ? spec.frame_deadline_ms : spec.lockstep ? 2000 : 80);
  const std::string dir = ego_output_dir(spec.out_dir, ego_id);
  std::vector<std::string> ego = {"--mode", config::name_of(spec.mode), "--codec", codec::codec_name(spec.codec), "--pose-deadline-ms", pose_deadline,
                                  "--frame-deadline-ms", frame_deadline, "--records", dir + "/records.pb", "--pictures", dir + "/png",
                                  "--picture-every", std::to_string(spec.picture_every), "--stats", dir + "/ego_stats.json", "--idle-exit", "60"};
  if (spec.eps > 0) ego.insert(ego.end(), {"--eps", std::to_string(spec.eps)});
  if (spec.mcap) ego.insert(ego.end(), {"--mcap", dir + "/run.mcap"});
  if (spec.foxglove_ws_port) ego.insert(ego.end(), {"--foxglove-ws", std::to_string(*spec.foxglove_ws_port + static_cast<int>(ego_index))});
  ego.insert(ego.end(), spec.ego_args.begin(), spec.ego_args.end());
  return ego;
}

// The egos that ask vehicle `id`: every ego but its own.
std::vector<std::string> askers_of(const RunSpec& spec, uint32_t id) {
  std::vector<std::string> egos;
  for (uint32_t e : spec.egos) {
    if (e != id) egos.push_back(std::to_string(e));
  }
  return egos;
}

Command vehicle_command(const RunSpec& spec, const VehicleRole& v) {
  const char* binary = v.ego && v.agent ? "actformer_vehicle" : v.ego ? "actformer_ego" : "actformer_agent";
  std::vector<std::string> args = {find_binary(spec.bin_dir, binary), "--id", std::to_string(v.id), "--backbone", config::name_of(spec.backbone)};
  if (v.agent) {
    args.insert(args.end(), {"--egos", join_comma_list(askers_of(spec, v.id)), "--agent-stats",
                             spec.out_dir + "/" + pubsub::agent_node_name(v.id) + "_stats.json"});
    args.insert(args.end(), spec.agent_args.begin(), spec.agent_args.end());
    if (spec.mcap) args.insert(args.end(), {"--agent-mcap", agent_mcap_path(spec.out_dir, v.id)});
    if (spec.foxglove_ws_port) args.insert(args.end(), {"--agent-foxglove-ws", std::to_string(agent_live_view_port(*spec.foxglove_ws_port, v.id))});
    // A vehicle process has the format flags once, its ego's; a partner alone is given the ego's.
    if ((spec.mcap || spec.foxglove_ws_port) && !v.ego) {
      const std::vector<std::string> format = recording_format_args(spec.ego_args);
      args.insert(args.end(), format.begin(), format.end());
    }
  }
  if (v.ego) {
    const auto index = static_cast<std::size_t>(std::find(spec.egos.begin(), spec.egos.end(), v.id) - spec.egos.begin());
    const std::vector<std::string> ego = ego_arguments(spec, v.id, index);
    args.insert(args.end(), ego.begin(), ego.end());
  }
  return {child_name(v), args};
}

}  // namespace

Status check_identities(const RunSpec& spec, const std::string& watcher) {
  if (spec.transport.security_dir.empty()) return Status::ok();
  std::vector<std::string> nodes = {"world", watcher};
  for (const VehicleRole& v : roles_of(spec)) {
    for (const std::string& node : node_names(v)) nodes.push_back(node);
  }
  for (const std::string& node : nodes) {
    if (auto files = pubsub::security_files(spec.transport.security_dir, node); !files.is_ok()) return files.status();
  }
  return Status::ok();
}

std::vector<Command> child_commands(const RunSpec& spec, const std::string& scenario_path) {
  const std::vector<VehicleRole> roles = roles_of(spec);
  std::vector<std::string> common = spec.dataset_args.empty() ? std::vector<std::string>{"--scenario", scenario_path} : spec.dataset_args;
  common.insert(common.end(), {"--domain", std::to_string(spec.transport.domain_id), "--transport", pubsub::transport_kind_name(spec.transport.kind)});
  if (!spec.transport.security_dir.empty()) common.insert(common.end(), {"--security", spec.transport.security_dir});
  std::vector<Command> commands;
  std::map<std::string, std::string> fault_node = {{"world", pubsub::kWorldNodeName}};
  std::vector<std::string> expected, egos;
  for (const VehicleRole& v : process_roles(roles, spec.separate_roles)) {
    commands.push_back(vehicle_command(spec, v));
    fault_node[commands.back().name] = fault_node_of(v);
    for (const std::string& node : node_names(v)) expected.push_back(node);
  }
  for (uint32_t e : spec.egos) egos.push_back(std::to_string(e));
  if (!spec.observer.empty()) expected.push_back(spec.observer);
  std::vector<std::string> world = {find_binary(spec.bin_dir, "actformer_world"), "--egos", join_comma_list(egos), "--wait-for", join_comma_list(expected),
                                    "--start-timeout", "60", "--progress", world_progress_path(spec)};
  if (spec.lockstep) world.insert(world.end(), {"--lockstep", "--lockstep-timeout", std::to_string(ChildSet::kLockstepTimeoutS)});
  commands.push_back({"world", world});

  const int agents = static_cast<int>(std::count_if(roles.begin(), roles.end(), [](const VehicleRole& v) { return v.agent; }));
  for (Command& c : commands) {
    c.args.insert(c.args.begin() + 1, common.begin(), common.end());
    if (const pubsub::FaultSpec faults = faults_of(spec, c.name, fault_node[c.name]); faults.any()) c.args.insert(c.args.end(), {"--faults", faults.to_string()});
    c.args.insert(c.args.end(), {"--traffic-json", spec.out_dir + "/" + c.name + ".traffic.json"});
    if (auto extra = spec.child_args.find(c.name); extra != spec.child_args.end()) {
      c.args.insert(c.args.end(), extra->second.begin(), extra->second.end());
    }
    if (!spec.link_netns.empty()) place_in_netns(spec, c, agents);
  }
  return commands;
}

std::string world_progress_path(const RunSpec& spec) { return spec.out_dir + "/world.progress"; }

Result<std::string> write_scenario(const RunSpec& spec) {
  std::error_code error;
  fs::create_directories(spec.out_dir, error);
  if (error) return Status::io(spec.out_dir + ": " + error.message());
  const std::string path = spec.out_dir + "/scenario.pbtxt";
  std::string text;
  google::protobuf::TextFormat::PrintToString(spec.scenario, &text);
  if (Status s = write_whole_file(path, text); !s.is_ok()) return s;
  return path;
}

Result<int> claim_agent_id(const std::string& out_dir, int agents, const std::string& host) {
  const fs::path dir = fs::path(out_dir) / "agent_ids";
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) return Status::io(dir.string() + ": " + error.message());
  for (int k = 1; k <= agents; ++k) {
    const fs::path claim = dir / ("agent_" + std::to_string(k));
    const int fd = ::open(claim.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd < 0) {
      if (errno == EEXIST && reclaimable(claim, host)) return k;
      if (errno == EEXIST) continue;
      return Status::io(claim.string() + ": " + std::strerror(errno));
    }
    const std::string line = host + " " + std::to_string(getpid()) + "\n";
    const bool written = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
    ::close(fd);
    if (!written) return Status::io(claim.string() + ": cannot write");
    return k;
  }
  return Status::invalid_argument("all " + std::to_string(agents) + " agent ids of " + out_dir + " are taken (more replicas than agents?)");
}

}  // namespace actformer::launcher
