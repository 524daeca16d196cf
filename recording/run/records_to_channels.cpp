#include "recording/run/records_to_channels.h"

#include <algorithm>

#include "recording/run/frame_names.h"
#include "recording/run/message_channels.h"
#include "recording/run/record_messages.h"

namespace actformer::recording {

Result<uint64_t> write_record_channels(const std::vector<config::FrameRecord>& records, uint32_t ego_id, ChannelSink& sink) {
  MessageChannels writer({&sink});
  const std::string ego = ego_frame(ego_id);
  uint64_t last_stamp = 0;
  for (const config::FrameRecord& record : records) {
    // Log times never go back, even if the ego's wall clock did.
    const uint64_t stamp = std::max(record_stamp_ns(record), last_stamp);
    last_stamp = stamp;
    Status s = writer.publish(ego_topic(ego_id, "detections"), box_scene(record, BoxKind::kDetection, ego, stamp), stamp);
    if (s.is_ok()) s = writer.publish(ego_topic(ego_id, "ground_truth"), box_scene(record, BoxKind::kGroundTruth, ego, stamp), stamp);
    if (s.is_ok()) s = writer.publish(ego_topic(ego_id, "stats"), frame_stats(record, ego_id, stamp), stamp);
    if (!s.is_ok()) return s;
  }
  return writer.counters().messages;
}

}  // namespace actformer::recording
