#pragma once
// The malformed samples a hostile peer sends, by kind: each is a
// well-formed DDS sample (typed) with hostile contents, or raw bytes under
// a project type name (see raw_writer.h) that no honest writer produces.

#include <string>
#include <utility>
#include <vector>

#include "common/pubsub/messages.h"

namespace actformer::testing {

template <class T>
using Named = std::vector<std::pair<std::string, T>>;

// Requests at agent 1, from ego 0 and from egos nobody knows.
Named<msg::QueryRequest> hostile_requests(const msg::AgentPose& agent_pose, const msg::Mat4& world_T_ego);
// Responses at ego 0 (random request ids: an attacker without the requests).
Named<msg::FeatureResponse> hostile_responses(uint64_t frame);
// Poses: forged far frames for agent 1, broken calibrations, unknown agents.
Named<msg::AgentPose> hostile_poses(const msg::AgentPose& real);
// WorldStates no vehicle may accept.
Named<msg::WorldState> hostile_world_states(const msg::WorldState& real);
// Raw CDR payloads (encapsulation first) that the generated deserializers
// must refuse: truncated, a boolean byte of 2, sequence lengths far past
// the data.
Named<std::vector<uint8_t>> raw_garbage(const std::vector<uint8_t>& real_request);

}  // namespace actformer::testing
