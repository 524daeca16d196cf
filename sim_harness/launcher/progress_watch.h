#pragma once
// What the launcher watches while a run goes: FrameDone on the run's domain
// (frames done, shown as progress with frames per second and ETA). With
// several egos, frames done is the count of the ego furthest on.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <map>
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
  static constexpr std::size_t kMaxEgos = 1024;
  std::atomic<uint64_t> done_{0};
  std::map<uint32_t, uint64_t> done_by_ego_;  // FrameDones by ego, under mutex_
  std::mutex mutex_;
  std::condition_variable changed_;
  bool tty_;
  uint64_t shown_ = ~0ull;
};


}  // namespace actformer::launcher
