#pragma once
// Where a run's channels go: an MCAP file (recording/mcap), a live
// Foxglove WebSocket view (recording/foxglove_ws), or both. A channel is a
// topic with a message encoding and a schema (Protobuf here: the schema's
// data is a serialized google.protobuf.FileDescriptorSet that holds the
// message type and everything it imports). Channels are added before any
// message is written on them; a sink gives each its own id.
//
// A sink is used from one thread; its implementations say whether they
// hand work to threads of their own.

#include <cstdint>
#include <string>
#include <string_view>

#include "common/core/status.h"

namespace actformer::recording {

struct Schema {
  std::string name;      // the fully qualified message type, e.g. "foxglove.Grid"
  std::string encoding;  // "protobuf"
  std::string data;      // for protobuf: a serialized FileDescriptorSet
};

struct Channel {
  std::string topic;             // e.g. "/ego_0/fused_bev"
  std::string message_encoding;  // "protobuf"
  Schema schema;
};

class ChannelSink {
 public:
  virtual ~ChannelSink() = default;
  // Registers a channel and returns its id; an error for an empty topic, an
  // unknown encoding or a topic added twice.
  virtual Result<uint16_t> add_channel(const Channel& channel) = 0;
  // One message on a channel this sink gave out, stamped with its log time
  // (nanoseconds since the Unix epoch); an error for an unknown channel.
  virtual Status write(uint16_t channel_id, uint64_t log_time_ns, std::string_view payload) = 0;
  // Whether a message on the channel would reach anyone now (a file: always;
  // a live view: while a client subscribes to it), so that a writer may
  // skip making a costly one (an image) nobody takes.
  virtual bool wants(uint16_t channel_id) const {
    (void)channel_id;
    return true;
  }
};

}  // namespace actformer::recording
