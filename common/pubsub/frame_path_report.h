#pragma once
// A node's report of the paths every frame uses (NodeReady, docs/WIRE.md):
// for each topic it reads from or writes to a peer node, whether its own
// endpoint has matched that peer's. The nodes declare their paths
// (declare_paths() on EgoNode, AgentNode and WorldFeed); main() starts the
// report, which checks every path each `period` on a thread of its own and
// publishes a NodeReady whenever one is matched or lost (and once at the
// start), and again every `refresh` even unchanged, so a report lost on the
// way (a corrupted sample is dropped after RTPS acknowledged it) is
// replaced within `refresh`. The world waits for every expected node's
// report to show all its paths matched before frame 0
// (sim_harness/world_server/start_gate.h).
//
// Declare every path before start(). The probes run on the report's
// thread: what they read must outlive the report (destroy it first).

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/pubsub/bus.h"
#include "common/pubsub/messages.h"

namespace actformer::pubsub {

// The node names an endpoint has matched (matched_reader_nodes() of a
// publisher, matched_writer_nodes() of a subscription).
using MatchProbe = std::function<std::vector<std::string>()>;

class FramePathReport {
 public:
  static Result<std::unique_ptr<FramePathReport>> create(Bus& bus);
  ~FramePathReport();

  // This node reads `topic` from `peer` (matched when the probe names it).
  void reads(const std::string& topic, const std::string& peer, MatchProbe probe);
  // This node writes `topic` to `peer`.
  void writes(const std::string& topic, const std::string& peer, MatchProbe probe);

  // The paths as they are now.
  msg::NodeReady current() const;
  // Publishes current() if it differs from what was last published, or if
  // `always`; true if it did.
  bool publish_if_changed(bool always = false);
  void start(std::chrono::milliseconds period = std::chrono::milliseconds(50),
             std::chrono::milliseconds refresh = std::chrono::seconds(1));

 private:
  struct Path {
    std::string topic, peer;
    bool outgoing;
    MatchProbe probe;
  };
  FramePathReport(Bus& bus, Publisher<msg::NodeReady> writer) : bus_(bus), writer_(std::move(writer)) {}

  Bus& bus_;
  Publisher<msg::NodeReady> writer_;
  std::vector<Path> paths_;
  std::optional<std::vector<bool>> published_;  // the matched flags last published
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

// Probes of a publisher's or a subscription's matches, for declare_paths().
template <class T>
MatchProbe readers_of(const Publisher<T>& publisher) {
  return [&publisher] { return publisher.matched_reader_nodes(); };
}
inline MatchProbe writers_of(const Subscription& subscription) {
  return [&subscription] { return subscription.matched_writer_nodes(); };
}

}  // namespace actformer::pubsub
