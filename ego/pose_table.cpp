#include "ego/pose_table.h"

#include <set>

#include "common/geometry/rigid_transform.h"
#include "common/protocol/messages_io.h"

namespace actformer::ego {

Status validate_pose(const msg::AgentPose& pose, const features::FeatureModel& model) {
  if (Status s = geometry::validate_rigid_transform(protocol::from_msg(pose.world_T_vehicle()), "world_T_vehicle"); !s.is_ok()) return s;
  if (pose.cameras().empty() || pose.cameras().size() > 16) return Status::invalid_argument("AgentPose must list 1 to 16 cameras");
  std::set<uint32_t> ids;
  for (const msg::CameraInfo& info : pose.cameras()) {
    if (!ids.insert(info.camera_id()).second) return Status::invalid_argument("duplicate camera id");
    if (Status s = protocol::camera_of(info).validate(); !s.is_ok()) return s;
    if (info.feature_dim() != static_cast<uint32_t>(model.channels()) || info.feature_stride() == 0 || info.feature_stride() > 64) {
      return Status::invalid_argument("camera " + std::to_string(info.camera_id()) + " feature layout does not match the model");
    }
    if (static_cast<uint32_t>(info.feature_codec()) > msg::CODEC_INT8) {
      return Status::invalid_argument("camera " + std::to_string(info.camera_id()) + " has an unknown feature codec");
    }
  }
  return Status::ok();
}

bool PoseTable::in_window(uint64_t frame) const {
  if (!current_) return true;
  const uint64_t low = *current_ > window_ ? *current_ - window_ : 0;
  return frame >= low && frame - low <= 2 * window_;
}

Result<PoseTable::Added> PoseTable::add(const msg::AgentPose& pose) {
  const uint32_t agent = pose.agent_id();
  if (!poses_.count(agent) && !aside_.count(agent) && poses_.size() + aside_.size() >= max_agents_) {
    return Status::invalid_argument("too many agents");
  }
  if (!in_window(pose.frame_id())) {
    auto& held = aside_[agent];
    held.push_back(pose);
    while (held.size() > per_agent()) held.pop_front();
    return Added::kHeldAside;
  }
  auto& history = poses_[agent];
  history[pose.frame_id()] = pose;
  // Before the first frame there is no window: keep the newest few.
  while (history.size() > per_agent()) history.erase(history.begin());
  return Added::kUsable;
}

bool PoseTable::advance_to(uint64_t frame) {
  const bool restarted = current_ && frame < *current_;
  if (restarted) poses_.clear();
  current_ = frame;
  for (auto agent = poses_.begin(); agent != poses_.end();) {
    auto& history = agent->second;
    for (auto it = history.begin(); it != history.end();) it = in_window(it->first) ? std::next(it) : history.erase(it);
    agent = history.empty() ? poses_.erase(agent) : std::next(agent);
  }
  for (auto agent = aside_.begin(); agent != aside_.end();) {
    auto& held = agent->second;
    for (auto it = held.begin(); it != held.end();) {
      if (!in_window(it->frame_id())) {
        ++it;
        continue;
      }
      auto& history = poses_[agent->first];
      history[it->frame_id()] = *it;
      while (history.size() > per_agent()) history.erase(history.begin());
      it = held.erase(it);
    }
    agent = held.empty() ? aside_.erase(agent) : std::next(agent);
  }
  return restarted;
}

const msg::AgentPose* PoseTable::find(uint32_t agent, uint64_t frame) const {
  const auto history = poses_.find(agent);
  if (history == poses_.end()) return nullptr;
  const auto it = history->second.find(frame);
  return it == history->second.end() ? nullptr : &it->second;
}

}  // namespace actformer::ego
