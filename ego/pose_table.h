#pragma once
// The partners' recent AgentPoses, by agent and frame id, as the ego uses
// them to pair a frame with its partners. Forged or regressing frame ids
// cannot poison it: only poses within `window` frames of the ego's current
// frame (set by advance_to) are usable, older ones are dropped as the ego
// moves on, and a current frame that goes backwards (a world restart)
// clears them. A pose outside the window is held aside, the newest few by
// arrival per agent, and becomes usable only if the ego's frame comes
// within its window (partners often see a restarted world's first frame
// before the ego does). Each agent holds at most 2 * window + 1 usable and
// as many held-aside poses; at most max_agents agents are held.
//
// Not thread-safe: the ego node calls it from its one thread.

#include <cstdint>
#include <deque>
#include <map>
#include <optional>

#include "common/core/status.h"
#include "common/features/feature_model.h"
#include "common/pubsub/messages.h"

namespace actformer::ego {

// Ok iff the pose is usable: rigid finite world_T_vehicle, 1..16 cameras
// with distinct ids and valid calibrations, and a feature layout that
// matches the model (dim, stride in 1..64, a known codec).
Status validate_pose(const msg::AgentPose& pose, const features::FeatureModel& model);

class PoseTable {
 public:
  explicit PoseTable(uint64_t window = 8, std::size_t max_agents = 256) : window_(window), max_agents_(max_agents) {}

  enum class Added { kUsable, kHeldAside };
  // Stores a validated pose; an error (nothing stored) when the agent table is full.
  Result<Added> add(const msg::AgentPose& pose);
  // The ego is now at `frame`: drops poses outside the window; true if the
  // frame went backwards and the table was cleared.
  bool advance_to(uint64_t frame);
  const msg::AgentPose* find(uint32_t agent, uint64_t frame) const;
  // The ego's current frame, once advance_to was called.
  std::optional<uint64_t> current() const { return current_; }

 private:
  bool in_window(uint64_t frame) const;
  uint64_t window_;
  std::size_t max_agents_;
  std::optional<uint64_t> current_;
  std::size_t per_agent() const { return static_cast<std::size_t>(2 * window_ + 1); }
  std::map<uint32_t, std::map<uint64_t, msg::AgentPose>> poses_;
  std::map<uint32_t, std::deque<msg::AgentPose>> aside_;  // by arrival, newest last
};

}  // namespace actformer::ego
