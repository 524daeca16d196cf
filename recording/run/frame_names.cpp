#include "recording/run/frame_names.h"

namespace actformer::recording {

std::string ego_frame(uint32_t ego_id) { return "ego_" + std::to_string(ego_id); }
std::string agent_frame(uint32_t agent_id) { return "agent_" + std::to_string(agent_id); }
std::string camera_frame(const std::string& vehicle, const std::string& camera) { return vehicle + "/" + camera; }
std::string ego_topic(uint32_t ego_id, const std::string& leaf) { return "/" + ego_frame(ego_id) + "/" + leaf; }
std::string agent_own_frame(uint32_t agent_id) { return agent_frame(agent_id) + "_own"; }
std::string agent_topic(uint32_t agent_id, const std::string& leaf) { return "/" + agent_frame(agent_id) + "/" + leaf; }

}  // namespace actformer::recording
