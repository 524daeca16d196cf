#pragma once
// Wires the simulated world into a vehicle's node: subscribes to WorldState,
// validates each sample for the vehicle it serves, stores it in the
// WorldHistory the simulated sensors read, and tells the node that the
// frame happened (a FrameTick). Only main() and tests create one; node
// logic never sees a WorldState.
//
// A sample is rejected (counted, logged, not stored, no tick) when it comes
// from another scenario (digest), lacks this vehicle as a connected actor
// with its own id, has more actors than max_actors, an actor id that is not
// its index, an unknown class, or a non-finite or non-positive box. A frame
// is ticked once per feed: several feeds may share one history (the nodes
// of one vehicle process), and each ticks its own node.

#include <atomic>
#include <functional>
#include <memory>
#include <optional>

#include "actformer/config/scenario.pb.h"
#include "common/pubsub/bus.h"
#include "common/pubsub/frame_path_report.h"
#include "common/pubsub/messages.h"
#include "common/vehicle/sensor_source.h"
#include "sim_harness/sensors/world_history.h"

namespace actformer::sim {

inline constexpr std::size_t kMaxWorldActors = 4096;

// Ok iff `state` is a frame of the scenario with `digest` that holds vehicle `vehicle_id`.
Status check_world_state(const msg::WorldState& state, uint64_t digest, uint32_t vehicle_id);

class WorldFeed {
 public:
  using Sink = std::function<void(const vehicle::FrameTick&)>;

  // Subscribes on `bus`; `sink` runs on the bus's callback thread.
  static Result<std::unique_ptr<WorldFeed>> create(pubsub::Bus& bus, const config::Scenario& scenario, uint32_t vehicle_id,
                                                   std::shared_ptr<WorldHistory> history, Sink sink);

  // The entry point of every sample: validate, store, tick. Never throws.
  Status accept(const msg::WorldState& state);
  // Declares the path frames start from: WorldState from the world.
  void declare_paths(pubsub::FramePathReport& report) const;
  uint64_t accepted() const { return accepted_; }
  uint64_t rejected() const { return rejected_; }

 private:
  WorldFeed(uint64_t digest, uint32_t vehicle_id, std::shared_ptr<WorldHistory> history, Sink sink)
      : digest_(digest), vehicle_id_(vehicle_id), history_(std::move(history)), sink_(std::move(sink)) {}

  uint64_t digest_;
  uint32_t vehicle_id_;
  std::shared_ptr<WorldHistory> history_;
  Sink sink_;
  std::atomic<uint64_t> accepted_{0}, rejected_{0};
  std::optional<std::pair<uint64_t, uint64_t>> last_ticked_;  // (run id, frame id) of the last tick; the transport's thread only
  std::optional<pubsub::Subscription> subscription_;  // last: stops callbacks first
};

}  // namespace actformer::sim
