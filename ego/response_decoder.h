#pragma once
// Turns one part of a partner's answer (a FeatureResponse carrying one
// camera, docs/WIRE.md "Recovery within the frame") into the samples the
// ego fuses, after checking it against what the ego asked and computes
// itself. check_part, before anything is decoded: frame and ego ids,
// exactly one camera, one of the pose's that the ask wanted, and `parts` /
// `part` matching the ask (part k carries the ask's k-th camera).
// decode_camera: a known codec and layout, the layout the request calls for,
// a validity bitmap equal to the ego's own projection, and payload sizes
// and values the decoder accepts. The first failure is the result, as a
// reason code, optionally followed by ": " and a detail ("frame_mismatch",
// "bad_payload: 1023 bytes, expected 1024"); nothing of a rejected part is
// used. Only a part whose sample passed its crc32 reaches this (the bus
// drops the others), so nothing corrupt is ever decoded.

#include <vector>

#include "common/features/feature_model.h"
#include "common/geometry/bev_grid.h"
#include "common/pubsub/messages.h"
#include "ego/frame_state.h"

namespace actformer::ego {

Status check_part(const msg::FeatureResponse& part, const FrameState& frame, const Ask& ask, const msg::AgentPose& pose, uint32_t ego_id);

Result<CameraSamples> decode_camera(const msg::CameraFeatures& camera, const FrameState& frame, const PendingRequest& pending,
                                    const msg::AgentPose& pose, const geometry::BevGridSpec& grid, const features::FeatureModel& model);

// check_part, then decode_camera of its camera.
Result<CameraSamples> decode_part(const msg::FeatureResponse& part, const FrameState& frame, const PendingRequest& pending,
                                  const Ask& ask, const msg::AgentPose& pose, const geometry::BevGridSpec& grid,
                                  const features::FeatureModel& model, uint32_t ego_id);

// True iff every time of an agent's AgentTiming is finite and in [0, 1e6] ms.
bool plausible_timing(const msg::AgentTiming& timing);
// The bytes a camera's part holds in features (payload, validity bitmap, int8 scales).
std::size_t camera_feature_bytes(const msg::CameraFeatures& camera);

}  // namespace actformer::ego
