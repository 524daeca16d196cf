#include "common/pubsub/link_stats_publisher.h"

namespace actformer::pubsub {

Result<std::unique_ptr<LinkStatsPublisher>> LinkStatsPublisher::create(Bus& bus) {
  auto writer = bus.publisher(topics::kLinkStats);
  if (!writer.is_ok()) return writer.status();
  return std::unique_ptr<LinkStatsPublisher>(new LinkStatsPublisher(bus, std::move(writer).value()));
}

LinkStatsPublisher::~LinkStatsPublisher() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

msg::LinkStats LinkStatsPublisher::next_window(uint64_t now_ns) {
  const auto totals = bus_.meter().snapshot().totals;
  msg::LinkStats stats;
  stats.node(bus_.node_name());
  stats.window_end_ns(now_ns);
  stats.window_ns(previous_ns_ ? now_ns - *previous_ns_ : 0);
  std::vector<msg::LinkStatEntry> entries;
  for (const auto& [key, count] : totals) {
    if (key.topic == topics::kLinkStats.name) continue;
    const accounting::TrafficCount before = previous_.count(key) ? previous_.at(key) : accounting::TrafficCount{};
    if (count.samples == before.samples) continue;
    msg::LinkStatEntry e;
    e.topic(key.topic);
    e.peer(key.peer);
    e.outgoing(key.direction == accounting::Direction::kSent);
    e.samples(count.samples - before.samples);
    e.payload_bytes(count.payload_bytes - before.payload_bytes);
    e.overhead_bytes(count.overhead_bytes - before.overhead_bytes);
    entries.push_back(std::move(e));
  }
  stats.entries(std::move(entries));
  previous_ = totals;
  previous_ns_ = now_ns;
  return stats;
}

void LinkStatsPublisher::start(std::chrono::milliseconds period) {
  thread_ = std::thread([this, period] {
    std::unique_lock lock(mutex_);
    while (!wake_.wait_for(lock, period, [this] { return stopping_; })) {
      const auto now = std::chrono::steady_clock::now().time_since_epoch();
      (void)publish_window(static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(now).count()));
    }
  });
}

}  // namespace actformer::pubsub
