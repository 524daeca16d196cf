// actformer_world: owns the simulated clock. Publishes WorldState at the
// scenario rate, or in lockstep (a frame advances only when the ego reports
// it done on FrameDone). Exits after the last frame or on SIGINT/SIGTERM.

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <random>
#include <thread>

#include <spdlog/fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "common/accounting/traffic_report.h"
#include "common/pubsub/dds/dds_bus.h"
#include "common/pubsub/dds/transport_cli.h"
#include "common/pubsub/link_stats_publisher.h"
#include "common/pubsub/messages.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/world/world.h"
#include "sim_harness/world_server/start_gate.h"

namespace {

namespace pubsub = actformer::pubsub;
namespace sim = actformer::sim;
using Clock = std::chrono::steady_clock;

// The newest frame the ego reported done in this world's run. FrameDone is
// transient-local, so a restarted world hears the FrameDones of its earlier
// run; their run id tells them apart.
class DoneTracker {
 public:
  explicit DoneTracker(uint64_t run_id) : run_id_(run_id) {}
  void report(uint64_t frame, uint64_t run_id) {
    std::lock_guard lock(mutex_);
    if (run_id != run_id_) {
      ++stale_;
      return;
    }
    if (!done_ || frame > *done_) done_ = frame;
    cv_.notify_all();
  }
  // True once `frame` is done; false on timeout or stop.
  bool wait(uint64_t frame, double timeout_s) {
    std::unique_lock lock(mutex_);
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    while (!(done_ && *done_ >= frame)) {
      if (pubsub::stop_requested() || Clock::now() >= deadline) return false;
      cv_.wait_until(lock, std::min(deadline, Clock::now() + std::chrono::milliseconds(50)));
    }
    return true;
  }
  uint64_t stale() {
    std::lock_guard lock(mutex_);
    return stale_;
  }

 private:
  const uint64_t run_id_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<uint64_t> done_;
  uint64_t stale_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace actformer;
  CLI::App app{"Simulated world server: publishes WorldState frames"};
  std::string scenario_name = sim::kDefaultScenario;
  int frames = 0;
  double rate = 0, lockstep_timeout = 10, start_timeout = 30;
  bool lockstep = false;
  std::vector<std::string> wait_for;
  app.add_option("--scenario", scenario_name, "built-in name or .pbtxt path");
  app.add_option("--frames", frames, "override the scenario's frame count")->check(CLI::NonNegativeNumber);
  app.add_option("--rate", rate, "override the scenario's rate (Hz)")->check(CLI::NonNegativeNumber);
  app.add_flag("--lockstep", lockstep, "advance only when the ego reports each frame done");
  app.add_option("--lockstep-timeout", lockstep_timeout, "seconds to wait for FrameDone before moving on");
  app.add_option("--wait-for", wait_for,
                 "nodes (e.g. ego_0 agent_1) whose frame paths must all be matched before frame 0: their WorldState readers, "
                 "and for egos and agents every path their NodeReady reports (lockstep default: ego_0)")
      ->delimiter(',');
  app.add_option("--start-timeout", start_timeout, "seconds to wait for those paths; then frame 0 goes anyway, and the log names what was missing");
  pubsub::TransportOptions transport;
  transport.add_to(app);
  CLI11_PARSE(app, argc, argv);

  auto scenario = sim::load_scenario(scenario_name);
  if (!scenario.is_ok()) {
    spdlog::error("{}", scenario.status().message());
    return 2;
  }
  if (frames > 0) scenario->set_frames(frames);
  if (rate > 0) scenario->set_rate_hz(rate);
  auto world = sim::World::create(*scenario);
  if (!world.is_ok()) {
    spdlog::error("{}", world.status().message());
    return 2;
  }
  auto transport_config = transport.resolve();
  if (!transport_config.is_ok()) {
    spdlog::error("{}", transport_config.status().message());
    return 2;
  }
  auto bus = pubsub::DdsBus::create("world", *transport_config);
  if (!bus.is_ok()) {
    spdlog::error("{}", bus.status().to_string());
    return 2;
  }
  auto link_stats = pubsub::LinkStatsPublisher::create(**bus);
  if (link_stats.is_ok()) (*link_stats)->start();
  auto publisher = (*bus)->publisher(pubsub::topics::kWorldState);
  if (!publisher.is_ok()) return 2;
  const uint64_t run_id = std::random_device{}() * 0x100000000ull + std::random_device{}();
  DoneTracker done(run_id);
  auto done_sub = (*bus)->subscribe(pubsub::topics::kFrameDone,
                                    [&](const msg::FrameDone& d, const pubsub::SampleInfo&) { done.report(d.frame_id(), d.run_id()); });
  if (!done_sub.is_ok()) return 2;

  pubsub::install_stop_handlers();
  if (lockstep && wait_for.empty()) wait_for = {pubsub::ego_node_name(0)};
  sim::StartGate gate(wait_for);
  auto ready_sub = (*bus)->subscribe(pubsub::topics::kNodeReady, [&gate](const msg::NodeReady& r, const pubsub::SampleInfo& info) {
    if (Status s = gate.accept(r, info.source); !s.is_ok() && gate.refused() <= 10) spdlog::warn("{}", s.message());
  });
  if (!ready_sub.is_ok()) return 2;
  const auto world_ends = [&] {
    return sim::WorldEnds{{pubsub::topics::kWorldState.name, publisher->matched_reader_nodes()},
                          {pubsub::topics::kFrameDone.name, done_sub->matched_writer_nodes()}};
  };
  const auto gate_opens = Clock::now();
  const std::vector<std::string> gaps = gate.wait(world_ends, std::chrono::duration<double>(start_timeout), pubsub::stop_requested);
  if (gaps.empty()) {
    spdlog::info("every frame path matched after {:.2f} s", std::chrono::duration<double>(Clock::now() - gate_opens).count());
  } else if (!pubsub::stop_requested()) {
    spdlog::warn("starting after {} s with {} frame paths not matched: {}", start_timeout, gaps.size(), fmt::join(gaps, "; "));
  }
  spdlog::info("scenario '{}': {} frames at {} Hz, {} actors, {}", scenario->name(), scenario->frames(),
               scenario->rate_hz(), world->actors().size(), lockstep ? "lockstep" : "real time");

  const auto period = std::chrono::duration<double>(1.0 / scenario->rate_hz());
  auto next = Clock::now();
  int missed = 0;
  for (int f = 0; f < scenario->frames() && !pubsub::stop_requested(); ++f) {
    msg::WorldState state = world->to_message();
    state.run_id(run_id);
    if (Status s = publisher->write(state); !s.is_ok()) spdlog::warn("{}", s.to_string());
    if (lockstep) {
      if (!done.wait(world->frame_id(), lockstep_timeout) && !pubsub::stop_requested()) {
        ++missed;
        spdlog::warn("frame {}: no FrameDone within {} s, moving on", world->frame_id(), lockstep_timeout);
      }
    } else {
      next += std::chrono::duration_cast<Clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
    if ((f + 1) % 10 == 0) spdlog::info("frame {}/{}", f + 1, scenario->frames());
    world->step();
  }
  (void)publisher->wait_for_acknowledgments(std::chrono::seconds(2));
  spdlog::info("{} after frame {} ({} lockstep timeouts, {} FrameDones of an earlier run ignored)",
               pubsub::stop_requested() ? "stopped" : "done", world->frame_id(), missed, done.stale());
  if (!transport.traffic_json.empty()) (void)accounting::write_traffic_json((*bus)->meter(), "world", transport.traffic_json);
  return 0;
}
