#include "common/accounting/bandwidth_meter.h"

#include <nlohmann/json.hpp>

namespace actformer::accounting {

TrafficCount& TrafficCount::operator+=(const TrafficCount& other) {
  samples += other.samples;
  payload_bytes += other.payload_bytes;
  overhead_bytes += other.overhead_bytes;
  return *this;
}

const char* direction_name(Direction direction) { return direction == Direction::kSent ? "sent" : "received"; }

namespace {

bool matches(const TrafficKey& key, Direction direction, const std::string& topic, const std::string& peer) {
  return key.direction == direction && (topic.empty() || key.topic == topic) && (peer.empty() || key.peer == peer);
}

nlohmann::json entries_to_json(const std::map<TrafficKey, TrafficCount>& entries) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [key, count] : entries) {
    out.push_back({{"direction", direction_name(key.direction)},
                   {"topic", key.topic},
                   {"peer", key.peer},
                   {"samples", count.samples},
                   {"payload_bytes", count.payload_bytes},
                   {"overhead_bytes", count.overhead_bytes}});
  }
  return out;
}

}  // namespace

TrafficCount TrafficSnapshot::sum(Direction direction, const std::string& topic, const std::string& peer) const {
  TrafficCount total;
  for (const auto& [key, count] : totals) {
    if (matches(key, direction, topic, peer)) total += count;
  }
  return total;
}

TrafficCount TrafficSnapshot::sum_frame(uint64_t frame_id, Direction direction, const std::string& topic) const {
  TrafficCount total;
  const auto frame = per_frame.find(frame_id);
  if (frame == per_frame.end()) return total;
  for (const auto& [key, count] : frame->second) {
    if (matches(key, direction, topic, "")) total += count;
  }
  return total;
}

nlohmann::json TrafficSnapshot::to_json() const {
  nlohmann::json frames = nlohmann::json::object();
  for (const auto& [frame_id, entries] : per_frame) frames[std::to_string(frame_id)] = entries_to_json(entries);
  return {{"totals", entries_to_json(totals)}, {"per_frame", frames}};
}

void BandwidthMeter::record(Direction direction, const std::string& topic, const std::string& peer,
                            std::optional<uint64_t> frame_id, std::size_t payload_bytes) {
  const TrafficCount count{1, payload_bytes, wire_.overhead_for(payload_bytes)};
  TrafficKey key{direction, topic, peer};
  std::lock_guard lock(mutex_);
  counts_.totals[key] += count;
  if (!frame_id) return;
  counts_.per_frame[*frame_id][std::move(key)] += count;
  while (counts_.per_frame.size() > frame_window_) counts_.per_frame.erase(counts_.per_frame.begin());
}

std::map<TrafficKey, TrafficCount> BandwidthMeter::frame_counts(uint64_t frame_id) const {
  std::lock_guard lock(mutex_);
  const auto it = counts_.per_frame.find(frame_id);
  return it == counts_.per_frame.end() ? std::map<TrafficKey, TrafficCount>{} : it->second;
}

TrafficSnapshot BandwidthMeter::snapshot() const {
  std::lock_guard lock(mutex_);
  return counts_;
}

}  // namespace actformer::accounting
