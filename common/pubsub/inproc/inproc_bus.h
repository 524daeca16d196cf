#pragma once
// The in-process backend, for deterministic unit tests of node logic.
// Several InProcessBus nodes share one InProcessHub. A write copies the
// sample and queues one delivery per subscribed reader; nothing is
// delivered until drain(), which runs callbacks in FIFO order (including
// deliveries queued by callbacks) until the queue is empty. Topics with the
// AgentPose and NodeReady profiles keep each writer's last sample for late
// subscribers (transient-local, as the DDS profiles' writer keep-last 1). Accounting uses the UDP wire model unless told otherwise.

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "common/pubsub/bus.h"

namespace actformer::pubsub {

class InProcessHub {
 public:
  // Runs queued deliveries until none is left; returns how many ran.
  std::size_t drain();
  std::size_t pending() const;

  // Used by InProcessBus writers and readers.
  Status bind_topic(const TopicSpec& spec);
  uint64_t add_reader(const TopicSpec& spec, const std::string& node, RawCallback callback);
  void remove_reader(uint64_t id);
  void publish(const TopicSpec& spec, const void* sample, const std::string& source);
  std::size_t readers_on(const std::string& topic) const;
  std::vector<std::string> reader_nodes_on(const std::string& topic) const;
  std::size_t writers_on(const std::string& topic) const;
  std::vector<std::string> writer_nodes_on(const std::string& topic) const;
  void add_writer(const std::string& topic, const std::string& node);
  void remove_writer(const std::string& topic, const std::string& node);

 private:
  struct Reader {
    std::string topic;
    std::string node;
    RawCallback callback;
  };
  struct Delivery {
    uint64_t reader_id;
    std::shared_ptr<void> sample;
    std::string source;
  };
  struct TopicState {
    std::string type_name;
    TopicQos qos;
    std::map<std::string, std::shared_ptr<void>> last_by_key;  // transient-local history
    std::map<std::string, std::string> source_by_key;
    std::multiset<std::string> writer_nodes;
  };

  mutable std::mutex mutex_;
  uint64_t next_reader_id_ = 1;
  std::map<uint64_t, Reader> readers_;
  std::map<std::string, TopicState> topics_;
  std::deque<Delivery> queue_;
};

class InProcessBus final : public Bus {
 public:
  InProcessBus(std::string node_name, std::shared_ptr<InProcessHub> hub,
               accounting::WireModel wire = accounting::WireModel::udp());

 protected:
  Result<std::unique_ptr<RawWriter>> open_writer(const TopicSpec& spec) override;
  Result<std::unique_ptr<RawReader>> open_reader(const TopicSpec& spec, RawCallback callback) override;

 private:
  std::shared_ptr<InProcessHub> hub_;
};

}  // namespace actformer::pubsub
