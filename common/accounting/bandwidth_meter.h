#pragma once
// Counts every sample a node writes or receives: serialized payload bytes
// (the type support's serialized size), samples, and the estimated RTPS
// overhead (WireModel). Counts are kept per (direction, topic, peer) for the
// whole run, and per (direction, topic, peer, frame id) for types that carry
// a frame id, for the most recent `frame_window` frame ids.
// Thread-safe: transports record from their own threads.

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "common/accounting/wire_model.h"

namespace actformer::accounting {

enum class Direction { kSent, kReceived };

struct TrafficCount {
  uint64_t samples = 0;
  uint64_t payload_bytes = 0;
  uint64_t overhead_bytes = 0;

  uint64_t total_bytes() const { return payload_bytes + overhead_bytes; }
  TrafficCount& operator+=(const TrafficCount& other);
};

struct TrafficKey {
  Direction direction;
  std::string topic;
  std::string peer;  // the destination of a write ("*" = all readers) or the source of a read
  auto operator<=>(const TrafficKey&) const = default;
};

struct TrafficSnapshot {
  std::map<TrafficKey, TrafficCount> totals;
  // frame id -> key -> count, for the retained frames.
  std::map<uint64_t, std::map<TrafficKey, TrafficCount>> per_frame;

  // Sum over all entries matching the filters (empty string = any).
  TrafficCount sum(Direction direction, const std::string& topic = "", const std::string& peer = "") const;
  TrafficCount sum_frame(uint64_t frame_id, Direction direction, const std::string& topic = "") const;
  nlohmann::json to_json() const;
};

class BandwidthMeter {
 public:
  explicit BandwidthMeter(WireModel wire = WireModel::udp(), std::size_t frame_window = 4096)
      : wire_(wire), frame_window_(frame_window) {}

  void record(Direction direction, const std::string& topic, const std::string& peer,
              std::optional<uint64_t> frame_id, std::size_t payload_bytes);
  TrafficSnapshot snapshot() const;
  // The counts of one frame id only (empty if not retained).
  std::map<TrafficKey, TrafficCount> frame_counts(uint64_t frame_id) const;
  const WireModel& wire() const { return wire_; }

 private:
  WireModel wire_;
  std::size_t frame_window_;
  mutable std::mutex mutex_;
  TrafficSnapshot counts_;
};

const char* direction_name(Direction direction);

}  // namespace actformer::accounting
