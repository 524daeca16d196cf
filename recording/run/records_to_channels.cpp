#include "recording/run/records_to_channels.h"

#include <algorithm>
#include <map>

#include "recording/run/frame_names.h"
#include "recording/run/record_messages.h"
#include "recording/schemas/schema_of.h"

namespace actformer::recording {
namespace {

class ChannelWriter {
 public:
  explicit ChannelWriter(ChannelSink& sink) : sink_(sink) {}
  Status write(const std::string& topic, const google::protobuf::Message& message, uint64_t stamp_ns) {
    auto it = ids_.find(topic);
    if (it == ids_.end()) {
      auto id = sink_.add_channel({topic, "protobuf", schema_of(*message.GetDescriptor())});
      if (!id.is_ok()) return id.status();
      it = ids_.emplace(topic, *id).first;
    }
    ++written_;
    return sink_.write(it->second, stamp_ns, message.SerializeAsString());
  }
  uint64_t written() const { return written_; }

 private:
  ChannelSink& sink_;
  std::map<std::string, uint16_t> ids_;
  uint64_t written_ = 0;
};

}  // namespace

Result<uint64_t> write_record_channels(const std::vector<config::FrameRecord>& records, uint32_t ego_id, ChannelSink& sink) {
  ChannelWriter writer(sink);
  const std::string ego = ego_frame(ego_id);
  uint64_t last_stamp = 0;
  for (const config::FrameRecord& record : records) {
    // Log times never go back, even if the ego's wall clock did.
    const uint64_t stamp = std::max(record_stamp_ns(record), last_stamp);
    last_stamp = stamp;
    Status s = writer.write(ego_topic(ego_id, "detections"), box_scene(record, BoxKind::kDetection, ego, stamp), stamp);
    if (s.is_ok()) s = writer.write(ego_topic(ego_id, "ground_truth"), box_scene(record, BoxKind::kGroundTruth, ego, stamp), stamp);
    if (s.is_ok()) s = writer.write(ego_topic(ego_id, "stats"), frame_stats(record, ego_id, stamp), stamp);
    if (!s.is_ok()) return s;
  }
  return writer.written();
}

}  // namespace actformer::recording
