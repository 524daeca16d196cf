#pragma once
// A topic: a name bound to a message type and a QoS profile. The profiles
// (reliability, durability, history, deadlines) are defined per backend in
// one place; node code only names them.

#include <string>

namespace actformer::pubsub {

enum class TopicQos {
  kWorldState,       // reliable, keep-last 4
  kAgentPose,        // reliable, transient-local, liveliness; writer keep-last 1 (each agent its own), reader keep-last 256
  kQueryRequest,     // reliable, transient-local, keep-last 16
  kFeatureResponse,  // reliable, transient-local, large samples (one per camera); writer keep-last 24, reader keep-last 256
  kDetections,       // best effort, keep-last 1
  kLinkStats,        // best effort, keep-last 1
  kFrameDone,        // reliable, transient-local, keep-last 16
  kNodeReady,        // reliable, transient-local; writer keep-last 1 (each node its own), reader keep-last 256
};

// How many times each sample of a profile is written. A reliable sample
// whose payload is corrupted on the way is lost for good: RTPS acknowledged
// it before the reader's CRC failed, so nothing resends it. The small
// samples a frame cannot do without (one datagram each: the world's frame,
// a partner's pose, an ego's FrameDone) are therefore written twice, and
// every reader keeps the first valid one of a frame (docs/WIRE.md
// "Copies"). Each copy is counted on the wire.
constexpr int copies_of(TopicQos qos) {
  return qos == TopicQos::kWorldState || qos == TopicQos::kAgentPose || qos == TopicQos::kFrameDone ? 2 : 1;
}

template <class T>
struct Topic {
  std::string name;
  TopicQos qos;
};

}  // namespace actformer::pubsub
