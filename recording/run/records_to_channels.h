#pragma once
// A record file's frames as the channels a record holds: /ego_E/detections,
// /ego_E/ground_truth and /ego_E/stats (no images, grids or transforms:
// records do not keep them), stamped with each record's wall time. Used by
// `actformer_records --mcap`.

#include <cstdint>
#include <vector>

#include "actformer/config/record.pb.h"
#include "recording/channel_sink.h"

namespace actformer::recording {

// Writes every record to `sink`; the number of messages written, or the
// first error.
Result<uint64_t> write_record_channels(const std::vector<config::FrameRecord>& records, uint32_t ego_id, ChannelSink& sink);

}  // namespace actformer::recording
