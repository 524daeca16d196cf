#include "sim_harness/launcher/attached_run.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <spdlog/spdlog.h>

#include "common/accounting/traffic_report.h"
#include "sim_harness/launcher/child_commands.h"
#include "sim_harness/launcher/fault_runner.h"
#include "sim_harness/launcher/progress_watch.h"
#include "sim_harness/launcher/summary_files.h"
#include "sim_harness/launcher/vehicle_roles.h"

namespace actformer::launcher {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

std::string host_name() {
  char name[256] = {};
  return gethostname(name, sizeof name - 1) == 0 ? name : "unknown";
}

}  // namespace

Status exec_child(const RunSpec& spec, const std::string& name) {
  auto scenario_path = write_scenario(spec);
  if (!scenario_path.is_ok()) return scenario_path.status();
  for (uint32_t ego : spec.egos) {
    std::error_code error;
    fs::create_directories(ego_output_dir(spec.out_dir, ego), error);
    if (error) return Status::io(ego_output_dir(spec.out_dir, ego) + ": " + error.message());
  }
  std::string child = name;
  if (name == kAnyAgent) {
    auto id = claim_agent_id(spec.out_dir, spec.scenario.connected().count() - 1, host_name());
    if (!id.is_ok()) return id.status();
    child = "agent_" + std::to_string(*id);
  }
  for (const Command& command : child_commands(spec, *scenario_path)) {
    if (command.name != child) continue;
    spdlog::info("launcher: {} runs {}", host_name(), child);
    std::vector<char*> argv;
    for (const std::string& arg : command.args) argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    return Status::io(command.args[0] + ": " + std::strerror(errno));
  }
  std::string names = "world";
  for (const VehicleRole& v : process_roles(vehicle_roles(spec.scenario.connected().count(), spec.egos, spec.mode), spec.separate_roles)) {
    names += ", " + child_name(v);
  }
  return Status::invalid_argument("'" + name + "' is not a process of this run (" + names + " or " + kAnyAgent + ")");
}

Result<nlohmann::json> observe(const RunSpec& spec, const std::atomic<bool>& stop, double start_timeout_s, double stall_timeout_s) {
  if (Status s = spec.transport.validate(); !s.is_ok()) return s;
  if (Status s = check_identities(spec, kConductor); !s.is_ok()) return s;
  std::error_code error;
  fs::create_directories(spec.out_dir, error);
  if (error) return Status::io(spec.out_dir + ": " + error.message());
  auto watch = ProgressWatch::create(kConductor, spec, /*read_world=*/true);
  if (!watch.is_ok()) return watch.status();
  FaultRunner faults(spec.process_faults, spec.out_dir);
  std::ofstream requests;
  if (!spec.process_faults.empty()) requests.open(spec.out_dir + "/" + kFaultRequests, std::ios::app);
  const FaultRunner::Apply ask_host = [&](const ProcessFault& f, int*) {
    if (!(requests << f.to_json().dump() << std::endl)) return Status::io(std::string(kFaultRequests) + ": cannot write");
    return Status::ok();
  };
  // Each ego writes its stats whole when it is done: the run is over once every one has.
  const auto every_ego_done = [&spec] {
    return std::all_of(spec.egos.begin(), spec.egos.end(),
                       [&spec](uint32_t ego) { return fs::exists(ego_output_dir(spec.out_dir, ego) + "/ego_stats.json"); });
  };
  const auto t0 = Clock::now();
  auto last_progress = t0;
  uint64_t last_done = 0;
  while (!every_ego_done()) {
    if (stop) return Status::io("interrupted");
    (*watch)->wait_for_frame(std::chrono::milliseconds(200));
    const auto now = Clock::now();
    const double elapsed_s = std::chrono::duration<double>(now - t0).count();
    (*watch)->show(elapsed_s);
    if (std::string failure = faults.fire_due(ask_host, (*watch)->frames_done(), elapsed_s); !failure.empty()) return Status::io(failure);
    if (const uint64_t done = (*watch)->frames_done(); done != last_done) {
      last_done = done;
      last_progress = now;
    }
    const double quiet_s = std::chrono::duration<double>(now - last_progress).count();
    if (last_done == 0 && quiet_s > start_timeout_s) {
      return Status::io("no frame done within " + std::to_string(start_timeout_s) + " s: are the world, the ego and the agents up?");
    }
    if (last_done > 0 && quiet_s > stall_timeout_s) {
      return Status::io("no frame done for " + std::to_string(stall_timeout_s) + " s after frame " + std::to_string(last_done));
    }
  }
  (*watch)->end_line();
  (void)accounting::write_traffic_json((*watch)->bus().meter(), kConductor, spec.out_dir + "/" + kConductor + ".traffic.json");
  nlohmann::json extra = {{"wall_s", std::chrono::duration<double>(Clock::now() - t0).count()}, {"host", host_name()},
                          {"scenario", spec.scenario.name()}};
  if (!spec.process_faults.empty()) extra["process_faults"] = faults.events();
  if (spec.transport.faults.any()) extra["transport_faults"] = spec.transport.faults.to_string();
  return write_run_summary(spec, extra);
}

}  // namespace actformer::launcher
