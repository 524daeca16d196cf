#pragma once
// The names of a run's channels and coordinate frames, one table for the
// recorder, the records converter, the live view and their readers
// (tools/node/*.mjs and docs/RECORDING.md list the same):
//   frames: "world"; a vehicle "ego_<id>" / "agent_<id>"; its camera
//     "<vehicle>/<camera name>" (OpenCV optical axes, as Foxglove's);
//   topics: "/tf" (FrameTransforms), and per ego "/ego_<id>/..." below.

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

}  // namespace actformer::recording
