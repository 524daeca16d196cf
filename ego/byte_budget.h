#pragma once
// A per-partner byte budget for one frame's response, a receive budget for
// all of a frame's responses together, and keeping the highest-I pairs that
// fit them.
//
// The cost of a kept pair is what its samples add to the response: one
// feature vector per valid pillar point (served channels x the codec's
// bytes per value), the upper bound of the agent's two layouts, plus its
// validity bits. keep_within_budget keeps a partner's kept pairs in order of
// falling score while their cost fits, over all its cameras (ties: lower
// camera, then lower cell first); the rest are dropped from the kept lists.
//
// LinkBudget sets the budget: fixed by flag, or automatic from what the
// partner's link delivered. For auto, after each answered request the
// transfer rate (response bytes / (request -> response - the agent's queue
// and serving)) times `fill` of the frame deadline is the next budget,
// changed by at most x2 up and /2 down per frame; a timeout halves it. It
// starts at `initial_bytes` and never goes below `min_bytes`.

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "common/pubsub/messages.h"
#include "ego/selection.h"

namespace actformer::ego {

// Bytes of response a kept pair with this validity costs.
std::size_t pair_cost_bytes(uint8_t ref_valid, int n_ref, int served_channels, std::size_t bytes_per_value);

// Keeps agent's highest-I pairs within budget_bytes; served_channels maps a
// camera id to its served channel count. Returns the cost kept.
std::size_t keep_within_budget(std::vector<CameraSelection>& selections, uint32_t agent, std::size_t budget_bytes, int n_ref,
                               const std::map<uint32_t, int>& served_channels, std::size_t bytes_per_value);

// Served channels by agent, then by camera.
using WireChannelsByAgent = std::map<uint32_t, std::map<uint32_t, int>>;

// The receive budget: keeps the highest-I pairs over every partner's
// cameras within budget_bytes, what all responses of a frame together may
// cost the ego (its downlink's share of a frame). Ties and the cost as
// keep_within_budget. Returns the cost kept.
std::size_t keep_within_receive_budget(std::vector<CameraSelection>& selections, std::size_t budget_bytes, int n_ref,
                                       const WireChannelsByAgent& served_channels, std::size_t bytes_per_value);

// Values per feature vector on the wire, by camera of `pose`: the
// projection's rank for the projected codec, the camera's feature_dim otherwise.
std::map<uint32_t, int> wire_channels(const msg::AgentPose& pose, msg::FeatureCodec codec, int projection_rank);

struct LinkBudgetOptions {
  std::size_t fixed_bytes = 0;  // > 0: this budget for every partner, every frame
  bool automatic = false;       // else: derive from the link (above)
  double fill = 0.6;
  std::size_t initial_bytes = 256 * 1024;
  std::size_t min_bytes = 16 * 1024;
};

class LinkBudget {
 public:
  LinkBudget(LinkBudgetOptions options, double frame_deadline_ms) : options_(options), frame_deadline_ms_(frame_deadline_ms) {}
  // 0: unlimited.
  std::size_t budget_for(uint32_t agent) const;
  void on_response(uint32_t agent, std::size_t response_bytes, double transfer_ms);
  void on_timeout(uint32_t agent);

 private:
  void set(uint32_t agent, double bytes);
  LinkBudgetOptions options_;
  double frame_deadline_ms_;
  std::map<uint32_t, double> budget_;  // automatic: by agent
};

}  // namespace actformer::ego
