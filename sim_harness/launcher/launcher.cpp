#include "sim_harness/launcher/launcher.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <fstream>
#include <thread>

#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include "common/accounting/traffic_report.h"
#include "common/config/record_io.h"
#include "common/process/child_process.h"
#include "common/pubsub/dds/dds_bus.h"
#include "common/pubsub/messages.h"
#include "sim_harness/launcher/run_summary.h"

namespace actformer::launcher {
namespace fs = std::filesystem;
namespace {

using Children = std::vector<std::pair<std::string, process::ChildProcess>>;

using Clock = std::chrono::steady_clock;

std::string find_binary(const std::string& bin_dir, const std::string& name) {
  for (const fs::path& candidate : {fs::path(bin_dir) / name, fs::path(bin_dir) / ".." / "agent" / name,
                                    fs::path(bin_dir) / ".." / "ego" / name, fs::path(bin_dir) / ".." / "sim_harness" / name}) {
    if (fs::exists(candidate)) return fs::canonical(candidate).string();
  }
  return (fs::path(bin_dir) / name).string();
}

void stop_all(Children& children) {
  for (auto& [name, child] : children) child.signal(SIGTERM);
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  for (auto& [name, child] : children) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (!child.wait_for(std::max(left, std::chrono::milliseconds(1)))) child.signal(SIGKILL);
  }
}

// The world waits this long for a FrameDone in lockstep; the launcher's grace
// for the world to follow the other children must cover it.
constexpr int kLockstepTimeoutS = 10;
constexpr int kWorldGraceS = kLockstepTimeoutS + 5;

// Why the run failed, or "" while it is healthy. A child that exits non-zero
// is named. Children that end cleanly before the world are fine (they stop
// after the last frame they saw) as long as the world follows within its
// grace; if it does not, the world is the one that is stuck.
std::string check_children(Children& children, bool world_done, bool all_frames_done,
                           std::optional<std::chrono::steady_clock::time_point>& early_exit, const std::string& out_dir) {
  for (auto& [name, child] : children) {
    const auto code = child.wait_for(std::chrono::milliseconds(0));
    if (code && *code != 0) return name + " exited with " + std::to_string(*code) + " (see " + out_dir + "/" + name + ".log)";
  }
  for (auto& [name, child] : children) {
    if (world_done || all_frames_done || !child.wait_for(std::chrono::milliseconds(0))) continue;
    if (!early_exit) {
      early_exit = std::chrono::steady_clock::now();
      spdlog::info("launcher: {} ended before the world; waiting up to {} s for the world", name, kWorldGraceS);
    }
    if (std::chrono::steady_clock::now() - *early_exit > std::chrono::seconds(kWorldGraceS)) {
      return "the world did not finish within " + std::to_string(kWorldGraceS) + " s after " + name +
             " ended (see " + out_dir + "/world.log)";
    }
    break;
  }
  return "";
}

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

Result<nlohmann::json> run(const RunSpec& spec, const std::atomic<bool>& stop) {
  fs::create_directories(spec.out_dir);
  const std::string scenario_path = spec.out_dir + "/scenario.pbtxt";
  {
    std::string text;
    google::protobuf::TextFormat::PrintToString(spec.scenario, &text);
    std::ofstream(scenario_path) << text;
  }
  const int cars = spec.scenario.connected().count();
  const int frames = spec.scenario.frames();
  const std::string domain = std::to_string(spec.transport.domain_id);
  const std::string transport = pubsub::transport_kind_name(spec.transport.kind);
  const std::string pose_deadline = std::to_string(spec.pose_deadline_ms > 0 ? spec.pose_deadline_ms : spec.lockstep ? 2000 : 100);
  const std::string frame_deadline = std::to_string(spec.frame_deadline_ms > 0 ? spec.frame_deadline_ms : spec.lockstep ? 2000 : 80);
  const std::vector<std::string> common = {"--scenario", scenario_path, "--domain", domain, "--transport", transport};
  auto with_common = [&](std::vector<std::string> args) {
    args.insert(args.begin() + 1, common.begin(), common.end());
    return args;
  };

  // Watch progress on FrameDone.
  auto bus = pubsub::DdsBus::create("launcher", spec.transport);
  if (!bus.is_ok()) return bus.status();
  std::atomic<uint64_t> done{0};
  auto progress = (*bus)->subscribe(pubsub::topics::kFrameDone, [&](const msg::FrameDone&, const pubsub::SampleInfo&) { ++done; });
  if (!progress.is_ok()) return progress.status();

  Children children;
  auto start = [&](const std::string& name, std::vector<std::string> args) -> Status {
    args.insert(args.end(), {"--traffic-json", spec.out_dir + "/" + name + ".traffic.json"});
    auto child = process::ChildProcess::spawn(args, spec.out_dir + "/" + name + ".log");
    if (!child.is_ok()) return child.status();
    children.emplace_back(name, std::move(child).value());
    return Status::ok();
  };
  Status started = Status::ok();
  const int agents = spec.mode == "single" ? 0 : cars - 1;  // single: the partners drive but nobody asks them
  for (int k = 1; k <= agents && started.is_ok(); ++k) {
    started = start("agent_" + std::to_string(k), with_common({find_binary(spec.bin_dir, "actformer_agent"), "--id", std::to_string(k)}));
  }
  if (started.is_ok()) {
    std::vector<std::string> ego_args = with_common({find_binary(spec.bin_dir, "actformer_ego"), "--mode", spec.mode, "--eps", std::to_string(spec.eps),
                                        "--codec", spec.codec, "--pose-deadline-ms", pose_deadline, "--frame-deadline-ms", frame_deadline,
                                        "--records", spec.out_dir + "/records.pb", "--pictures", spec.out_dir + "/png",
                                        "--picture-every", std::to_string(spec.picture_every), "--stats", spec.out_dir + "/ego_stats.json",
                                        "--idle-exit", "60"});
    ego_args.insert(ego_args.end(), spec.ego_args.begin(), spec.ego_args.end());
    started = start("ego", ego_args);
  }
  if (started.is_ok()) {
    std::string expected = "ego_0";
    for (int k = 1; k <= agents; ++k) expected += ",agent_" + std::to_string(k);
    std::vector<std::string> world = with_common({find_binary(spec.bin_dir, "actformer_world"), "--wait-for", expected,
                                                  "--start-timeout", "60"});
    if (spec.lockstep) world.insert(world.end(), {"--lockstep", "--lockstep-timeout", std::to_string(kLockstepTimeoutS)});
    started = start("world", world);
  }
  if (!started.is_ok()) {
    stop_all(children);
    return started;
  }

  const auto t0 = Clock::now();
  std::string failure;
  const std::size_t ego_index = static_cast<std::size_t>(agents), world_index = ego_index + 1;
  const bool tty = isatty(fileno(stderr));
  std::optional<Clock::time_point> early_exit;
  uint64_t shown = ~0ull;
  bool world_done = false;
  while (failure.empty()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (stop) {
      failure = "interrupted";
      break;
    }
    const uint64_t now_done = done;
    if (now_done != shown && (tty || now_done % 10 == 0 || now_done == static_cast<uint64_t>(frames))) {
      shown = now_done;
      const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      const double fps = now_done / std::max(elapsed, 1e-3);
      std::fprintf(stderr, "%s[%-11s %2d cars] frame %4llu/%d  %5.1f fps  ETA %5.0f s%s", tty ? "\r" : "", spec.mode.c_str(), cars,
                   static_cast<unsigned long long>(now_done), frames, fps, fps > 0 ? (frames - now_done) / fps : 0.0, tty ? " " : "\n");
    }
    // The world first: the others may end just before it does.
    if (!world_done && children[world_index].second.wait_for(std::chrono::milliseconds(0)) == 0) world_done = true;
    failure = check_children(children, world_done, done >= static_cast<uint64_t>(frames), early_exit, spec.out_dir);
    if (world_done && children[ego_index].second.wait_for(std::chrono::milliseconds(0)) == 0) break;
  }
  if (tty) std::fprintf(stderr, "\n");
  stop_all(children);
  (void)accounting::write_traffic_json((*bus)->meter(), "launcher", spec.out_dir + "/launcher.traffic.json");
  if (!failure.empty()) return Status::io(failure);

  auto records = config::read_records(spec.out_dir + "/records.pb");
  if (!records.is_ok()) return records.status();
  nlohmann::json stats;
  std::ifstream in(spec.out_dir + "/ego_stats.json");
  if (in) stats = nlohmann::json::parse(in, nullptr, false);
  nlohmann::json summary = summarize(*records, stats.is_discarded() ? nlohmann::json::object() : stats, frames);
  summary["wall_s"] = std::chrono::duration<double>(Clock::now() - t0).count();
  std::ofstream(spec.out_dir + "/summary.json") << summary.dump(2) << "\n";
  return summary;
}

}  // namespace actformer::launcher
