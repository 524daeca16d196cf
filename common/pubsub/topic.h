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

template <class T>
struct Topic {
  std::string name;
  TopicQos qos;
};

}  // namespace actformer::pubsub
