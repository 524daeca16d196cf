#pragma once
// Publishes a node's traffic on the LinkStats topic (docs/WIRE.md):
// bytes and samples sent and received per topic and peer over the last
// window, from the bus's BandwidthMeter. publish_window() sends one window;
// start() does so every `period` on a thread of its own until destroyed.
// LinkStats itself is not counted in the windows it reports.

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "common/pubsub/bus.h"
#include "common/pubsub/messages.h"

namespace actformer::pubsub {

class LinkStatsPublisher {
 public:
  static Result<std::unique_ptr<LinkStatsPublisher>> create(Bus& bus);
  ~LinkStatsPublisher();

  // The traffic since the previous window, as one LinkStats sample.
  msg::LinkStats next_window(uint64_t now_ns);
  Status publish_window(uint64_t now_ns) { return writer_.write(next_window(now_ns)); }
  void start(std::chrono::milliseconds period = std::chrono::seconds(1));

 private:
  LinkStatsPublisher(Bus& bus, Publisher<msg::LinkStats> writer) : bus_(bus), writer_(std::move(writer)) {}

  Bus& bus_;
  Publisher<msg::LinkStats> writer_;
  std::map<accounting::TrafficKey, accounting::TrafficCount> previous_;
  std::optional<uint64_t> previous_ns_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace actformer::pubsub
