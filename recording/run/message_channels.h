#pragma once
// Protobuf messages onto a set of sinks by topic: a topic's channel (its
// schema from schema_of) is added to every sink the first time a message
// is published on it; a sink that refuses a channel is left out of that
// topic from then on. The message is serialized once for all sinks. The
// sinks are borrowed and must outlive this.

#include <map>
#include <string>
#include <vector>

#include <google/protobuf/message.h>

#include "recording/channel_sink.h"

namespace actformer::recording {

struct MessageChannelCounters {
  uint64_t messages = 0;      // writes a sink accepted
  uint64_t write_errors = 0;  // writes a sink refused
};

class MessageChannels {
 public:
  explicit MessageChannels(std::vector<ChannelSink*> sinks) : sinks_(std::move(sinks)) {}
  // Ok when every sink took the message; otherwise the first refusal (of
  // the channel or of the write); the other sinks still get it.
  Status publish(const std::string& topic, const google::protobuf::Message& message, uint64_t stamp_ns);
  // Whether a message on `topic` would reach any sink now (ChannelSink::
  // wants); true for a topic not published yet, whose channel publish adds.
  bool wanted(const std::string& topic) const;
  const MessageChannelCounters& counters() const { return counters_; }

 private:
  std::vector<ChannelSink*> sinks_;
  std::map<std::string, std::vector<int>> channel_ids_;  // topic -> id per sink (-1: the sink refused it)
  MessageChannelCounters counters_;
};

}  // namespace actformer::recording
