#pragma once
// The thin typed publish/subscribe interface node code depends on. A Bus is
// one node's connection to the others (a DDS participant, or a handle on an
// in-process hub). Every write and every received sample is counted in the
// bus's BandwidthMeter, whatever the backend.
//
// Callbacks run on a backend thread (DDS) or inside InProcessHub::drain();
// the sample reference is valid for the duration of the callback only. A
// callback that throws is counted (callback_exceptions()) and logged; the
// subscription keeps delivering.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "common/accounting/bandwidth_meter.h"
#include "common/core/status.h"
#include "common/pubsub/topic.h"
#include "common/pubsub/type_support.h"

namespace actformer::pubsub {

struct SampleInfo {
  std::string source;  // node name of the writer
};

struct TopicSpec {
  std::string name;
  TopicQos qos;
  const TypeSupport* type;
};

// Backend side of a writer.
class RawWriter {
 public:
  virtual ~RawWriter() = default;
  virtual Status write(const void* sample) = 0;
  virtual std::size_t matched_readers() const = 0;
  // The node names of the matched readers (one entry per reader; a reader of
  // a participant not yet discovered shows as its GUID prefix).
  virtual std::vector<std::string> matched_reader_nodes() const = 0;
  // Waits until every matched reliable reader acknowledged what was written.
  virtual Status wait_for_acknowledgments(std::chrono::milliseconds timeout) = 0;
  // Samples written from now on expire `lifespan` after their write (0:
  // never): the writer drops them from its history, sent or not, repaired
  // no more and never replayed to a late joiner (DDS Lifespan QoS,
  // docs/WIRE.md "No stale traffic").
  virtual Status set_lifespan(std::chrono::milliseconds lifespan) = 0;
};

// Backend side of a subscription; destroying it stops the callbacks.
class RawReader {
 public:
  virtual ~RawReader() = default;
  virtual std::size_t matched_writers() const = 0;
  // The node names of the matched writers, as matched_reader_nodes().
  virtual std::vector<std::string> matched_writer_nodes() const = 0;
};

using RawCallback = std::function<void(const void* sample, const SampleInfo& info)>;

// Accounting shared by all typed publishers (non-template part).
class CountingWriter {
 public:
  CountingWriter(std::unique_ptr<RawWriter> raw, TopicSpec spec, accounting::BandwidthMeter* meter)
      : raw_(std::move(raw)), spec_(std::move(spec)), meter_(meter) {}
  Status write(const void* sample);
  RawWriter& raw() { return *raw_; }
  const RawWriter& raw() const { return *raw_; }

 private:
  std::unique_ptr<RawWriter> raw_;
  TopicSpec spec_;
  accounting::BandwidthMeter* meter_;
};

template <class T>
class Publisher {
 public:
  explicit Publisher(std::unique_ptr<CountingWriter> writer) : writer_(std::move(writer)) {}
  // Written copies_of(topic qos) times; each copy counted when the backend accepted it.
  Status write(const T& sample) { return writer_->write(&sample); }
  std::size_t matched_readers() const { return writer_->raw().matched_readers(); }
  std::vector<std::string> matched_reader_nodes() const { return writer_->raw().matched_reader_nodes(); }
  Status wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    return writer_->raw().wait_for_acknowledgments(timeout);
  }
  // See RawWriter::set_lifespan.
  Status set_lifespan(std::chrono::milliseconds lifespan) { return writer_->raw().set_lifespan(lifespan); }

 private:
  std::unique_ptr<CountingWriter> writer_;
};

class Subscription {
 public:
  explicit Subscription(std::unique_ptr<RawReader> reader) : reader_(std::move(reader)) {}
  std::size_t matched_writers() const { return reader_->matched_writers(); }
  std::vector<std::string> matched_writer_nodes() const { return reader_->matched_writer_nodes(); }

 private:
  std::unique_ptr<RawReader> reader_;
};

class Bus {
 public:
  Bus(std::string node_name, accounting::WireModel wire) : node_name_(std::move(node_name)), meter_(wire) {}
  virtual ~Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  template <class T>
  Result<Publisher<T>> publisher(const Topic<T>& topic) {
    TopicSpec spec{topic.name, topic.qos, &type_support<T>()};
    auto raw = open_writer(spec);
    if (!raw.is_ok()) return raw.status();
    return Publisher<T>(std::make_unique<CountingWriter>(std::move(raw).value(), std::move(spec), &meter_));
  }

  template <class T>
  Result<Subscription> subscribe(const Topic<T>& topic,
                                 std::type_identity_t<std::function<void(const T&, const SampleInfo&)>> callback) {
    TopicSpec spec{topic.name, topic.qos, &type_support<T>()};
    auto raw = open_reader(spec, counting_callback(spec, [cb = std::move(callback)](const void* s, const SampleInfo& i) {
                             cb(*static_cast<const T*>(s), i);
                           }));
    if (!raw.is_ok()) return raw.status();
    return Subscription(std::move(raw).value());
  }

  const std::string& node_name() const { return node_name_; }
  uint64_t callback_exceptions() const { return callback_exceptions_; }
  // Samples not delivered because they repeated the sample before them
  // from the same node: the copies of copies_of (topic.h; copy_filter.h).
  uint64_t duplicate_copies() const { return duplicate_copies_; }
  accounting::BandwidthMeter& meter() { return meter_; }
  const accounting::BandwidthMeter& meter() const { return meter_; }

 protected:
  virtual Result<std::unique_ptr<RawWriter>> open_writer(const TopicSpec& spec) = 0;
  virtual Result<std::unique_ptr<RawReader>> open_reader(const TopicSpec& spec, RawCallback callback) = 0;

 private:
  RawCallback counting_callback(const TopicSpec& spec, RawCallback inner);

  std::string node_name_;
  accounting::BandwidthMeter meter_;
  std::atomic<uint64_t> callback_exceptions_{0};
  std::atomic<uint64_t> duplicate_copies_{0};
};

}  // namespace actformer::pubsub
