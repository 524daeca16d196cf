#include "recording/run/message_channels.h"

#include "recording/schemas/schema_of.h"

namespace actformer::recording {

Status MessageChannels::publish(const std::string& topic, const google::protobuf::Message& message, uint64_t stamp_ns) {
  Status first = Status::ok();
  auto [it, added] = channel_ids_.try_emplace(topic);
  if (added) {
    const Channel channel{topic, "protobuf", schema_of(*message.GetDescriptor())};
    for (ChannelSink* sink : sinks_) {
      auto id = sink->add_channel(channel);
      if (!id.is_ok() && first.is_ok()) first = id.status();
      it->second.push_back(id.is_ok() ? *id : -1);
    }
  }
  const std::string payload = message.SerializeAsString();
  for (std::size_t s = 0; s < sinks_.size(); ++s) {
    if (it->second[s] < 0) continue;
    Status written = sinks_[s]->write(static_cast<uint16_t>(it->second[s]), stamp_ns, payload);
    if (written.is_ok()) {
      ++counters_.messages;
      continue;
    }
    ++counters_.write_errors;
    if (first.is_ok()) first = std::move(written);
  }
  return first;
}

bool MessageChannels::wanted(const std::string& topic) const {
  const auto it = channel_ids_.find(topic);
  if (it == channel_ids_.end()) return true;
  for (std::size_t s = 0; s < sinks_.size(); ++s) {
    if (it->second[s] >= 0 && sinks_[s]->wants(static_cast<uint16_t>(it->second[s]))) return true;
  }
  return false;
}

}  // namespace actformer::recording
