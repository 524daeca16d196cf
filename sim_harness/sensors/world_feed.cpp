#include "sim_harness/sensors/world_feed.h"

#include <cmath>

#include <spdlog/spdlog.h>

#include "common/config/scenario_loader.h"

namespace actformer::sim {
namespace {

bool finite_box(const msg::Actor& a) {
  for (double v : a.center()) if (!std::isfinite(v) || std::abs(v) > 1e6) return false;
  for (double v : a.size()) if (!std::isfinite(v) || v <= 0 || v > 100) return false;
  for (double v : a.velocity()) if (!std::isfinite(v)) return false;
  return std::isfinite(a.yaw());
}

}  // namespace

Status check_world_state(const msg::WorldState& state, uint64_t digest, uint32_t vehicle_id) {
  if (state.scenario_digest() != digest) return Status::invalid_argument("WorldState is from another scenario (digest differs)");
  if (state.actors().size() > kMaxWorldActors) return Status::invalid_argument("WorldState has more than " + std::to_string(kMaxWorldActors) + " actors");
  if (state.actors().size() <= vehicle_id) return Status::invalid_argument("WorldState lacks vehicle " + std::to_string(vehicle_id));
  for (std::size_t i = 0; i < state.actors().size(); ++i) {
    const msg::Actor& a = state.actors()[i];
    if (a.id() != i) return Status::invalid_argument("actor at index " + std::to_string(i) + " has id " + std::to_string(a.id()));
    if (static_cast<uint32_t>(a.object_class()) > msg::CLASS_CYCLIST) return Status::invalid_argument("actor " + std::to_string(i) + " has an unknown class");
    if (!finite_box(a)) return Status::invalid_argument("actor " + std::to_string(i) + " has a non-finite or empty box");
  }
  if (!state.actors()[vehicle_id].connected()) return Status::invalid_argument("actor " + std::to_string(vehicle_id) + " is not a connected vehicle");
  return Status::ok();
}

Result<std::unique_ptr<WorldFeed>> WorldFeed::create(pubsub::Bus& bus, const config::Scenario& scenario, uint32_t vehicle_id,
                                                     std::shared_ptr<WorldHistory> history, Sink sink) {
  std::unique_ptr<WorldFeed> feed(new WorldFeed(config::scenario_digest(scenario), vehicle_id, std::move(history), std::move(sink)));
  WorldFeed* self = feed.get();
  auto sub = bus.subscribe(pubsub::topics::kWorldState,
                           [self](const msg::WorldState& s, const pubsub::SampleInfo&) { (void)self->accept(s); });
  if (!sub.is_ok()) return sub.status();
  feed->subscription_.emplace(std::move(sub).value());
  return feed;
}

Status WorldFeed::accept(const msg::WorldState& state) {
  if (Status s = check_world_state(state, digest_, vehicle_id_); !s.is_ok()) {
    ++rejected_;
    spdlog::warn("vehicle {}: WorldState frame {} rejected: {}", vehicle_id_, state.frame_id(), s.message());
    return s;
  }
  auto frame = std::make_shared<WorldFrame>();
  frame->frame_id = state.frame_id();
  frame->sim_time_ns = state.sim_time_ns();
  frame->run_id = state.run_id();
  frame->actors.reserve(state.actors().size());
  for (const msg::Actor& a : state.actors()) frame->actors.push_back(from_message(a));
  const WorldHistory::Push pushed = history_->push(frame);
  if (pushed == WorldHistory::Push::kRestarted) spdlog::info("vehicle {}: frame ids went back to {}: the world restarted", vehicle_id_, state.frame_id());
  // A frame the history already held is new to this feed when another feed
  // of the process stored it first (a vehicle process: one history, a feed per node).
  const bool ticked_before = last_ticked_ && last_ticked_->first == state.run_id() && state.frame_id() <= last_ticked_->second;
  if (pushed == WorldHistory::Push::kDuplicate && ticked_before) return Status::ok();
  last_ticked_.emplace(state.run_id(), state.frame_id());
  ++accepted_;
  if (sink_) sink_({state.frame_id(), state.sim_time_ns(), state.last_frame(), state.run_id()});
  return Status::ok();
}

void WorldFeed::declare_paths(pubsub::FramePathReport& report) const {
  report.reads(pubsub::topics::kWorldState.name, pubsub::kWorldNodeName, pubsub::writers_of(*subscription_));
}

}  // namespace actformer::sim
