#pragma once
// Turns one partner's FeatureResponse into the samples the ego fuses, after
// checking it against what the ego asked and computes itself:
// frame and ego ids, only requested cameras (each once, all of them for a
// sampled request), a known codec and layout, the layout the request calls
// for, a validity bitmap equal to the ego's own projection, and payload
// sizes and values the decoder accepts. The first failure is the result,
// as a reason code, optionally followed by ": " and a detail
// ("frame_mismatch", "bad_payload: 1023 bytes, expected 1024"); nothing
// of a rejected response is used.

#include <vector>

#include "common/features/feature_model.h"
#include "common/geometry/bev_grid.h"
#include "common/pubsub/messages.h"
#include "ego/frame_state.h"

namespace actformer::ego {

Result<std::vector<CameraSamples>> decode_response(const msg::FeatureResponse& response, const FrameState& frame,
                                                   const PendingRequest& pending, const msg::AgentPose& pose,
                                                   const geometry::BevGridSpec& grid, const features::FeatureModel& model,
                                                   uint32_t ego_id);

// True iff every time of an agent's AgentTiming is finite and in [0, 1e6] ms.
bool plausible_timing(const msg::AgentTiming& timing);
// The bytes a response holds in features (payloads, validity bitmaps, int8 scales).
std::size_t response_feature_bytes(const msg::FeatureResponse& response);

}  // namespace actformer::ego
