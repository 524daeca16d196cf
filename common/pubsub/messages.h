#pragma once
// The DDS topic types (generated from idl/) and the topics of docs/WIRE.md,
// each bound to its message type and QoS profile.

#include <string>

#include "actformer/msg/agent_pose.h"
#include "actformer/msg/detections.h"
#include "actformer/msg/link_stats.h"
#include "actformer/msg/node_ready.h"
#include "actformer/msg/query.h"
#include "actformer/msg/world_state.h"
#include "common/pubsub/topic.h"
#include "common/pubsub/type_support.h"

namespace actformer::pubsub {

namespace topics {
inline const Topic<msg::WorldState> kWorldState{"WorldState", TopicQos::kWorldState};
inline const Topic<msg::AgentPose> kAgentPose{"AgentPose", TopicQos::kAgentPose};
inline const Topic<msg::QueryRequest> kQueryRequest{"QueryRequest", TopicQos::kQueryRequest};
inline const Topic<msg::FeatureResponse> kFeatureResponse{"FeatureResponse", TopicQos::kFeatureResponse};
inline const Topic<msg::Detections> kDetections{"Detections", TopicQos::kDetections};
inline const Topic<msg::LinkStats> kLinkStats{"LinkStats", TopicQos::kLinkStats};
inline const Topic<msg::FrameDone> kFrameDone{"FrameDone", TopicQos::kFrameDone};
inline const Topic<msg::NodeReady> kNodeReady{"NodeReady", TopicQos::kNodeReady};
// Requests travel on one topic per partner, responses on one per ego, so
// nobody receives samples meant for someone else.
inline Topic<msg::QueryRequest> query_request_for(uint32_t agent_id) {
  return {"QueryRequest_agent_" + std::to_string(agent_id), TopicQos::kQueryRequest};
}
inline Topic<msg::FeatureResponse> feature_response_for(uint32_t ego_id) {
  return {"FeatureResponse_ego_" + std::to_string(ego_id), TopicQos::kFeatureResponse};
}
}  // namespace topics

// The participant names of the nodes; DDS-Security identities carry them as
// their CN, so a secure peer cannot write under another node's name.
inline std::string agent_node_name(uint32_t agent_id) { return "agent_" + std::to_string(agent_id); }
inline std::string ego_node_name(uint32_t ego_id) { return "ego_" + std::to_string(ego_id); }
inline constexpr const char* kWorldNodeName = "world";
// True for the names of the nodes that report their frame paths (NodeReady):
// ego_<N> and agent_<N>.
bool reports_frame_paths(const std::string& node_name);

// Samples of every topic type dropped as malformed in this process.
uint64_t malformed_samples_total();
// Samples of any topic type dropped for a checksum mismatch, in this process.
uint64_t corrupt_samples_total();

template <> const TypeSupport& type_support<msg::WorldState>();
template <> const TypeSupport& type_support<msg::AgentPose>();
template <> const TypeSupport& type_support<msg::QueryRequest>();
template <> const TypeSupport& type_support<msg::FeatureResponse>();
template <> const TypeSupport& type_support<msg::Detections>();
template <> const TypeSupport& type_support<msg::LinkStats>();
template <> const TypeSupport& type_support<msg::FrameDone>();
template <> const TypeSupport& type_support<msg::NodeReady>();

}  // namespace actformer::pubsub
