#pragma once
// Everything the ego holds about the frame in progress, from the tick to
// the published detections. Owned by EgoNode; read by the response decoder,
// the fusion pipeline and the record builder.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/pubsub/messages.h"
#include "common/vehicle/camera_features.h"
#include "common/vehicle/sensor_source.h"
#include "ego/clock_estimator.h"
#include "ego/mode.h"
#include "ego/partner_answer.h"
#include "ego/psa_fusion.h"
#include "ego/selection.h"

namespace actformer::ego {

// One partner's requests of this frame and the parts that answered them.
struct PendingRequest {
  std::map<uint32_t, std::size_t> selection_of_camera;  // camera id -> index into FrameState::selections
  bool whole_maps = false;
  // The answered samples fuse at weight 1 instead of their pairs' I: whole
  // maps (no selection), and the learned head, whose I is the probability
  // that a pair adds evidence the ego lacks (its training target), not a
  // confidence in that evidence (the fusion's range confidence still
  // weighs them).
  bool full_weight = false;
  PartnerAnswer answer;  // the asks (first, re-asks) and the parts held (partner_answer.h)
  int64_t sent_ns() const { return answer.asks.empty() ? 0 : answer.asks.front().sent_ns; }
};

struct FrameState {
  enum class Stage { kWaitPoses, kWaitResponses };

  vehicle::FrameTick tick;
  geometry::Mat4 world_T_ego = geometry::Mat4::Identity();
  vehicle::FrameFeatures own;
  Stage stage = Stage::kWaitPoses;
  int64_t started_ns = 0, selection_started_ns = 0, requests_ns = 0;
  double own_sensing_ms = 0, pose_wait_ms = 0, selection_ms = 0;
  std::map<uint32_t, msg::AgentPose> poses;          // the partners' poses used, by agent
  std::vector<CameraSelection> own_selections, selections;
  std::map<uint32_t, PendingRequest> pending;        // by agent
  struct Outcome {
    config::OutcomeKind kind = config::OUTCOME_UNSPECIFIED;
    std::string detail;  // error: the agent's status; rejected: the failed check
  };
  std::map<uint32_t, Outcome> outcome;               // by agent
  std::map<uint32_t, double> latency_ms;             // first request -> the last part taken, by agent
  std::map<uint32_t, double> decode_ms;              // by agent, over its parts
  std::map<uint32_t, msg::AgentTiming> agent_timing; // as the response reported it, by agent
  std::map<uint32_t, std::size_t> budget_bytes;      // the byte budget applied, by agent (none: unlimited)
  std::vector<CameraSamples> samples;                // partner samples to fuse (the held parts, moved in at finish)
  std::vector<CameraSamples> own_samples;            // the ego's own cameras at every own hit
  std::map<uint32_t, ClockEstimate> clocks;          // the partners' clock estimates when the frame finished
};

}  // namespace actformer::ego
