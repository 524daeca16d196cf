#pragma once
// The messages a FrameRecord alone gives (so both the live recorder and
// `actformer_records --mcap` make them): its detections or its ground truth
// as a SceneUpdate of cubes in the ego frame, and its numbers as a
// FrameStats. Every SceneUpdate first deletes all entities of its channel,
// so a viewer shows exactly this frame's boxes.

#include <cstdint>
#include <string>

#include "actformer/config/record.pb.h"
#include "actformer/recording/run_stats.pb.h"
#include "foxglove/SceneUpdate.pb.h"

namespace actformer::recording {

enum class BoxKind { kDetection, kGroundTruth };

// Cubes centred on each box, yawed, sized length x width x height; red
// detections (opacity from the score), green truth (dark green: no
// connected vehicle sees it). Metadata: class and score.
foxglove::SceneUpdate box_scene(const config::FrameRecord& record, BoxKind kind, const std::string& ego_frame_id, uint64_t stamp_ns);

// The record's numbers; bytes per partner summed over its topics (peer
// "agent_<id>"), both directions, payload plus overhead.
FrameStats frame_stats(const config::FrameRecord& record, uint32_t ego_id, uint64_t stamp_ns);

// The stamp a record's messages carry when nothing better is known: its
// wall time (system clock when the ego finished the frame).
uint64_t record_stamp_ns(const config::FrameRecord& record);

}  // namespace actformer::recording
