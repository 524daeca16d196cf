#pragma once
// What the launcher watches while a run goes: FrameDone on the run's domain
// (frames done, shown as progress with frames per second and ETA), and at
// the end the ego's files, turned into the run's summary.json.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>

#include <nlohmann/json.hpp>

#include "common/core/status.h"
#include "common/pubsub/dds/dds_bus.h"
#include "sim_harness/launcher/launcher.h"

namespace actformer::launcher {

class ProgressWatch {
 public:
  // Joins the run's domain as `name`; the watcher's own traffic is never
  // faulted. With `read_world`, it also reads WorldState, so a world told to
  // wait for `name` sees it.
  static Result<std::unique_ptr<ProgressWatch>> create(const std::string& name, const RunSpec& spec, bool read_world = false);

  uint64_t frames_done() const { return done_; }
  // Returns once a FrameDone arrives or `timeout` passes.
  void wait_for_frame(std::chrono::milliseconds timeout);
  // Prints progress when it changed (every frame on a terminal, else every
  // 10th and the last). On a terminal the line is redrawn; end_line() ends it.
  void show(double elapsed_s);
  void end_line() const;
  pubsub::DdsBus& bus() { return *bus_; }

 private:
  ProgressWatch(const RunSpec& spec, std::unique_ptr<pubsub::DdsBus> bus);

  const RunSpec& spec_;
  std::unique_ptr<pubsub::DdsBus> bus_;
  std::optional<pubsub::Subscription> subscription_;
  std::optional<pubsub::Subscription> world_subscription_;
  std::atomic<uint64_t> done_{0};
  std::mutex mutex_;
  std::condition_variable changed_;
  bool tty_;
  uint64_t shown_ = ~0ull;
};

// Reads <out_dir>/records.pb and ego_stats.json, writes summary.json with
// `extra` merged in (wall time, faults), and returns it.
Result<nlohmann::json> write_run_summary(const RunSpec& spec, const nlohmann::json& extra);

}  // namespace actformer::launcher
