#include "sim_harness/launcher/launcher.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <spdlog/spdlog.h>

#include "common/accounting/traffic_report.h"
#include "sim_harness/launcher/child_commands.h"
#include "sim_harness/launcher/child_set.h"
#include "sim_harness/launcher/fault_runner.h"
#include "sim_harness/launcher/progress_watch.h"
#include "sim_harness/launcher/recording_merge.h"
#include "sim_harness/launcher/summary_files.h"
#include "sim_harness/launcher/vehicle_roles.h"

namespace actformer::launcher {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kLauncherWatch = "launcher";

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

Result<nlohmann::json> run(const RunSpec& given, const std::atomic<bool>& stop) {
  RunSpec spec = given;
  // Process faults are keyed on the frames the watch sees: the world waits
  // for the watch before frame 0, or a fast run could end before it saw one.
  if (!spec.process_faults.empty() && spec.observer.empty()) spec.observer = kLauncherWatch;
  if (Status s = spec.transport.validate(); !s.is_ok()) return s;
  if (!spec.link_netns.empty() && spec.transport.kind != pubsub::TransportConfig::Kind::kUdp) {
    return Status::invalid_argument("network-namespace links need the UDP transport");
  }
  if (!spec.link_netns.empty() && spec.egos != std::vector<uint32_t>{0}) {
    return Status::invalid_argument("network-namespace links hold one ego, vehicle 0 (--egos 0)");
  }
  if (spec.egos.empty()) return Status::invalid_argument("--egos none: no vehicle runs an ego, so nothing asks, fuses or is graded");
  if (Status s = check_identities(spec, kLauncherWatch); !s.is_ok()) return s;
  for (uint32_t ego : spec.egos) {
    std::error_code error;
    fs::create_directories(ego_output_dir(spec.out_dir, ego), error);
    if (error) return Status::io(ego_output_dir(spec.out_dir, ego) + ": " + error.message());
  }
  auto scenario_path = write_scenario(spec);
  if (!scenario_path.is_ok()) return scenario_path.status();
  // A fresh run: a progress file left in the folder by an earlier one must
  // not be resumed (a world restarted during this run resumes this run's).
  std::error_code removed;
  fs::remove(world_progress_path(spec), removed);
  const auto frames = static_cast<uint64_t>(spec.scenario.frames());
  auto watch = ProgressWatch::create(kLauncherWatch, spec, /*read_world=*/!spec.observer.empty());
  if (!watch.is_ok()) return watch.status();

  ChildSet children(spec.out_dir);
  std::vector<std::string> egos;  // the children that run an ego
  for (const Command& command : child_commands(spec, *scenario_path)) {
    if (Status s = children.start(command.name, command.args); !s.is_ok()) return s;
  }
  for (const VehicleRole& v : process_roles(vehicle_roles(spec.scenario.connected().count(), spec.egos, spec.mode), spec.separate_roles)) {
    if (v.ego) egos.push_back(child_name(v));
  }
  const auto egos_done = [&] {
    return std::all_of(egos.begin(), egos.end(), [&](const std::string& name) { return children.exit_code(name).has_value(); });
  };
  FaultRunner faults(spec.process_faults, spec.out_dir);

  const auto t0 = Clock::now();
  std::string failure;
  bool world_done = false;
  while (failure.empty()) {
    (*watch)->wait_for_frame(std::chrono::milliseconds(100));
    if (stop) {
      failure = "interrupted";
      break;
    }
    const uint64_t now_done = (*watch)->frames_done();
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    (*watch)->show(elapsed);
    failure = faults.fire_due([&](const ProcessFault& f, int* pid) { return children.apply(f, pid); }, now_done, elapsed);
    if (!failure.empty()) break;
    // The world first: the others may end just before it does.
    if (!world_done && children.exit_code("world") == 0) world_done = true;
    failure = children.check(world_done, now_done >= frames);
    if (world_done && egos_done()) break;
  }
  (*watch)->end_line();
  children.stop_all();
  (void)accounting::write_traffic_json((*watch)->bus().meter(), "launcher", spec.out_dir + "/launcher.traffic.json");
  if (!failure.empty()) return Status::io(failure);

  nlohmann::json extra = {{"wall_s", std::chrono::duration<double>(Clock::now() - t0).count()}, {"cpu_s", children.cpu_seconds()}};
  if (!spec.process_faults.empty()) extra["process_faults"] = faults.events();
  if (spec.transport.faults.any()) extra["transport_faults"] = spec.transport.faults.to_string();
  if (spec.mcap) extra["recording"] = merge_run_recordings(spec);
  return write_run_summary(spec, extra);
}

}  // namespace actformer::launcher
