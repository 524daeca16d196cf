#pragma once
// The recording schema of a Protobuf message type: its full name, encoding
// "protobuf", and a FileDescriptorSet holding the type's file and every
// file it imports (dependencies first), as MCAP and the Foxglove WebSocket
// protocol carry it, so a reader decodes the messages with no .proto of
// its own.

#include <google/protobuf/descriptor.h>

#include "recording/channel_sink.h"

namespace actformer::recording {

Schema schema_of(const google::protobuf::Descriptor& type);

template <typename Message>
Schema schema_of() {
  return schema_of(*Message::descriptor());
}

}  // namespace actformer::recording
