#pragma once
// Answers QueryRequests from the frames in a FrameRing (docs/ARCHITECTURE.md):
// decode each camera's mask, reproject the requested pillars with the
// request's world_T_ego and the agent's own pose at that frame,
// bilinear-sample the valid points, quantize, and reply. Per camera it sends
// the support pixels instead of per-point samples when those are fewer.
//
// Every request gets a response, with the cameras in the request's order
// (whole maps: every camera of the frame in its order, or only the listed
// ones, masks ignored, when the request lists cameras: a re-ask). A bad one
// gets an error status and a reason instead of features, and is counted by
// status. A re-ask (attempt > 0) is served like any request, from the ring:
// nothing is captured again. The agent node cuts the answer into one part
// per camera for the wire (response_parts.h).

#include <array>
#include <atomic>
#include <cstdint>

#include "actformer/msg/query.h"
#include "common/vehicle/frame_ring.h"

namespace actformer::agent {

inline constexpr int kNumResponseStatus = msg::RESPONSE_OVER_LIMIT + 1;

// What one request may cost. A request over a limit gets
// RESPONSE_OVER_LIMIT before any mask is decoded: the work (projections)
// and memory (points, samples) of a request grow with cells x n_ref per
// camera, and the cameras are this agent's own (each at most once), so
// these two bounds cap both. The defaults admit a 512 x 512 grid.
struct RequestLimits {
  int max_cells = 512 * 512;
  int max_ref_points = 8;
};

class RequestServer {
 public:
  explicit RequestServer(uint32_t agent_id, RequestLimits limits = {}) : agent_id_(agent_id), limits_(limits) {}

  msg::FeatureResponse serve(const msg::QueryRequest& request, const vehicle::FrameRing& ring);
  uint64_t count(msg::ResponseStatus status) const { return counts_[status].load(); }

 private:
  msg::FeatureResponse error(const msg::QueryRequest& request, msg::ResponseStatus status, const std::string& reason);

  uint32_t agent_id_;
  RequestLimits limits_;
  std::array<std::atomic<uint64_t>, kNumResponseStatus> counts_{};
};

}  // namespace actformer::agent
