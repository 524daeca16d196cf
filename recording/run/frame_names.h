#pragma once
// The names of a run's channels and coordinate frames, one table for the
// recorder, the records converter, the live view and their readers
// (tools/node/*.mjs and docs/RECORDING.md list the same):
//   frames: "world"; a vehicle "ego_<id>" / "agent_<id>" (the pose the
//     ego has of partner <id>); a partner's own recording of itself
//     "agent_<id>_own"; a vehicle's camera "<vehicle>/<camera name>"
//     (OpenCV optical axes, as Foxglove's);
//   topics: "/tf" (the ego's FrameTransforms), per ego "/ego_<id>/..." and
//     per partner recording itself "/agent_<id>/..." below.
// The ego's names and a partner's own never meet, so a partner's
// recording merged into the ego's file (mcap_merge.h) clashes with nothing.

#include <cstdint>
#include <string>

namespace actformer::recording {

inline const std::string kWorldFrame = "world";
inline const std::string kTransformsTopic = "/tf";

std::string ego_frame(uint32_t ego_id);                                // "ego_0"
std::string agent_frame(uint32_t agent_id);                            // "agent_3"
std::string camera_frame(const std::string& vehicle, const std::string& camera);  // "agent_3/CAM_FRONT"

// Per ego: "/ego_<id>/<leaf>" with leaf one of
//   camera/<name> (CompressedImage), detections and ground_truth (SceneUpdate),
//   fused_bev and interest/agent_<k> (Grid), stats (actformer.recording.FrameStats).
std::string ego_topic(uint32_t ego_id, const std::string& leaf);

// A partner recording itself (AgentRecorder): its vehicle frame
// "agent_<id>_own", and topics "/agent_<id>/<leaf>" with leaf one of
//   tf (FrameTransforms: world -> agent_<id>_own -> its cameras),
//   camera/<name> (CompressedImage, frame "agent_<id>_own/<name>").
std::string agent_own_frame(uint32_t agent_id);                        // "agent_3_own"
std::string agent_topic(uint32_t agent_id, const std::string& leaf);  // "/agent_3/camera/CAM_FRONT"

}  // namespace actformer::recording
