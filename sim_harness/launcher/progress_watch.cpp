#include "sim_harness/launcher/progress_watch.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "common/config/vocabulary.h"
#include "common/pubsub/messages.h"
#include "sim_harness/launcher/run_summary.h"

namespace actformer::launcher {

ProgressWatch::ProgressWatch(const RunSpec& spec, std::unique_ptr<pubsub::DdsBus> bus)
    : spec_(spec), bus_(std::move(bus)), tty_(isatty(fileno(stderr))) {}

Result<std::unique_ptr<ProgressWatch>> ProgressWatch::create(const std::string& name, const RunSpec& spec, bool read_world) {
  pubsub::TransportConfig transport = spec.transport;
  transport.faults = {};
  auto bus = pubsub::DdsBus::create(name, transport);
  if (!bus.is_ok()) return bus.status();
  std::unique_ptr<ProgressWatch> watch(new ProgressWatch(spec, std::move(bus).value()));
  ProgressWatch* self = watch.get();
  auto subscription = self->bus_->subscribe(pubsub::topics::kFrameDone, [self](const msg::FrameDone& d, const pubsub::SampleInfo&) {
    {
      std::lock_guard lock(self->mutex_);
      auto count = self->done_by_ego_.find(d.ego_id());
      if (count == self->done_by_ego_.end() && self->done_by_ego_.size() >= kMaxEgos) return;
      const uint64_t frames = ++self->done_by_ego_[d.ego_id()];
      self->done_ = std::max<uint64_t>(self->done_, frames);
    }
    self->changed_.notify_all();  // wakes the watch loop at once, so frame-triggered faults fire on time
  });
  if (!subscription.is_ok()) return subscription.status();
  watch->subscription_.emplace(std::move(subscription).value());
  if (read_world) {
    auto world = self->bus_->subscribe(pubsub::topics::kWorldState, [](const msg::WorldState&, const pubsub::SampleInfo&) {});
    if (!world.is_ok()) return world.status();
    watch->world_subscription_.emplace(std::move(world).value());
  }
  return watch;
}

void ProgressWatch::wait_for_frame(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  const uint64_t seen = done_;
  changed_.wait_for(lock, timeout, [&] { return done_ != seen; });
}

void ProgressWatch::show(double elapsed_s) {
  const uint64_t done = done_;
  const auto frames = static_cast<uint64_t>(spec_.scenario.frames());
  if (done == shown_ || !(tty_ || done % 10 == 0 || done == frames)) return;
  shown_ = done;
  const double fps = done / std::max(elapsed_s, 1e-3);
  std::fprintf(stderr, "%s[%-11s %2d cars] frame %4llu/%llu  %5.1f fps  ETA %5.0f s%s", tty_ ? "\r" : "", config::name_of(spec_.mode),
               spec_.scenario.connected().count(), static_cast<unsigned long long>(done), static_cast<unsigned long long>(frames), fps,
               fps > 0 && done < frames ? (frames - done) / fps : 0.0, tty_ ? " " : "\n");
}

void ProgressWatch::end_line() const {
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace actformer::launcher
