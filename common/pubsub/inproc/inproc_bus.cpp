#include "common/pubsub/inproc/inproc_bus.h"

namespace actformer::pubsub {

Status InProcessHub::bind_topic(const TopicSpec& spec) {
  std::lock_guard lock(mutex_);
  auto [it, inserted] = topics_.try_emplace(spec.name, TopicState{spec.type->type_name(), spec.qos, {}, {}, {}});
  if (!inserted && it->second.type_name != spec.type->type_name()) {
    return Status::invalid_argument("topic '" + spec.name + "' carries " + it->second.type_name + ", not " +
                                    spec.type->type_name());
  }
  return Status::ok();
}

uint64_t InProcessHub::add_reader(const TopicSpec& spec, const std::string& node, RawCallback callback) {
  std::lock_guard lock(mutex_);
  const uint64_t id = next_reader_id_++;
  readers_[id] = Reader{spec.name, node, std::move(callback)};
  const TopicState& topic = topics_.at(spec.name);
  for (const auto& [key, sample] : topic.last_by_key) queue_.push_back({id, sample, topic.source_by_key.at(key)});
  return id;
}

void InProcessHub::remove_reader(uint64_t id) {
  std::lock_guard lock(mutex_);
  readers_.erase(id);
}

void InProcessHub::publish(const TopicSpec& spec, const void* sample, const std::string& source) {
  std::shared_ptr<void> copy = spec.type->clone(sample);
  std::lock_guard lock(mutex_);
  TopicState& topic = topics_.at(spec.name);
  if (topic.qos == TopicQos::kAgentPose || topic.qos == TopicQos::kNodeReady) {
    const std::string key = source + "/" + spec.type->key(sample).value_or("");  // the last sample of each writer
    topic.last_by_key[key] = copy;
    topic.source_by_key[key] = source;
  }
  for (const auto& [id, reader] : readers_) {
    if (reader.topic == spec.name) queue_.push_back({id, copy, source});
  }
}

std::size_t InProcessHub::readers_on(const std::string& topic) const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& [id, reader] : readers_) n += reader.topic == topic;
  return n;
}

std::vector<std::string> InProcessHub::reader_nodes_on(const std::string& topic) const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> nodes;
  for (const auto& [id, reader] : readers_) {
    if (reader.topic == topic) nodes.push_back(reader.node);
  }
  return nodes;
}

std::size_t InProcessHub::writers_on(const std::string& topic) const {
  std::lock_guard lock(mutex_);
  const auto it = topics_.find(topic);
  return it == topics_.end() ? 0 : it->second.writer_nodes.size();
}

std::vector<std::string> InProcessHub::writer_nodes_on(const std::string& topic) const {
  std::lock_guard lock(mutex_);
  const auto it = topics_.find(topic);
  if (it == topics_.end()) return {};
  return {it->second.writer_nodes.begin(), it->second.writer_nodes.end()};
}

void InProcessHub::add_writer(const std::string& topic, const std::string& node) {
  std::lock_guard lock(mutex_);
  topics_.at(topic).writer_nodes.insert(node);
}

void InProcessHub::remove_writer(const std::string& topic, const std::string& node) {
  std::lock_guard lock(mutex_);
  auto& nodes = topics_.at(topic).writer_nodes;
  if (auto it = nodes.find(node); it != nodes.end()) nodes.erase(it);
}

std::size_t InProcessHub::pending() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

std::size_t InProcessHub::drain() {
  std::size_t delivered = 0;
  while (true) {
    Delivery delivery;
    RawCallback callback;
    {
      std::lock_guard lock(mutex_);
      if (queue_.empty()) return delivered;
      delivery = std::move(queue_.front());
      queue_.pop_front();
      const auto reader = readers_.find(delivery.reader_id);
      if (reader == readers_.end()) continue;  // unsubscribed meanwhile
      callback = reader->second.callback;
    }
    callback(delivery.sample.get(), SampleInfo{delivery.source});
    ++delivered;
  }
}

namespace {

class InProcessWriter final : public RawWriter {
 public:
  InProcessWriter(std::shared_ptr<InProcessHub> hub, TopicSpec spec, std::string source)
      : hub_(std::move(hub)), spec_(std::move(spec)), source_(std::move(source)) {
    hub_->add_writer(spec_.name, source_);
  }
  ~InProcessWriter() override { hub_->remove_writer(spec_.name, source_); }
  Status write(const void* sample) override {
    hub_->publish(spec_, sample, source_);
    return Status::ok();
  }
  std::size_t matched_readers() const override { return hub_->readers_on(spec_.name); }
  std::vector<std::string> matched_reader_nodes() const override { return hub_->reader_nodes_on(spec_.name); }
  Status wait_for_acknowledgments(std::chrono::milliseconds) override { return Status::ok(); }
  // The hub delivers every sample at the next drain and keeps no clock, so
  // no sample outlives a lifespan: only checked.
  Status set_lifespan(std::chrono::milliseconds lifespan) override {
    if (lifespan.count() < 0) return Status::invalid_argument("a lifespan cannot be negative");
    return Status::ok();
  }

 private:
  std::shared_ptr<InProcessHub> hub_;
  TopicSpec spec_;
  std::string source_;
};

class InProcessReader final : public RawReader {
 public:
  InProcessReader(std::shared_ptr<InProcessHub> hub, std::string topic, uint64_t id)
      : hub_(std::move(hub)), topic_(std::move(topic)), id_(id) {}
  ~InProcessReader() override { hub_->remove_reader(id_); }
  std::size_t matched_writers() const override { return hub_->writers_on(topic_); }
  std::vector<std::string> matched_writer_nodes() const override { return hub_->writer_nodes_on(topic_); }

 private:
  std::shared_ptr<InProcessHub> hub_;
  std::string topic_;
  uint64_t id_;
};

}  // namespace

InProcessBus::InProcessBus(std::string node_name, std::shared_ptr<InProcessHub> hub, accounting::WireModel wire)
    : Bus(std::move(node_name), wire), hub_(std::move(hub)) {}

Result<std::unique_ptr<RawWriter>> InProcessBus::open_writer(const TopicSpec& spec) {
  if (Status s = hub_->bind_topic(spec); !s.is_ok()) return s;
  return std::unique_ptr<RawWriter>(std::make_unique<InProcessWriter>(hub_, spec, node_name()));
}

Result<std::unique_ptr<RawReader>> InProcessBus::open_reader(const TopicSpec& spec, RawCallback callback) {
  if (Status s = hub_->bind_topic(spec); !s.is_ok()) return s;
  const uint64_t id = hub_->add_reader(spec, node_name(), std::move(callback));
  return std::unique_ptr<RawReader>(std::make_unique<InProcessReader>(hub_, spec.name, id));
}

}  // namespace actformer::pubsub
