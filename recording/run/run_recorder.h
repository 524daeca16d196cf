#pragma once
// A FrameObserver that turns each finished frame of one ego into channels
// (frame_names.h) on every sink it was given: an MCAP file, a live
// Foxglove view, or both. Per frame, stamped with the frame's capture time:
//   /tf                      world -> the ego and every partner it had a
//                            pose of, and each vehicle -> its cameras;
//   /ego_E/camera/<name>     the ego's own images (when its sensors keep
//                            them: SensorSource::keep_images), JPEG;
//   /ego_E/detections        the published boxes; /ego_E/ground_truth the
//                            grader's (run it after a grader);
//   /ego_E/fused_bev         the fused objectness;
//   /ego_E/interest/agent_K  the interest map that chose what to ask K;
//   /ego_E/stats             bytes, outcomes and stage times (FrameStats).
// Channels are added on first use (MessageChannels). A sink that fails is
// counted and logged (the first failure), and the run goes on.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <google/protobuf/message.h>

#include "ego/frame_observer.h"
#include "recording/channel_sink.h"
#include "recording/run/camera_images.h"
#include "recording/run/message_channels.h"

namespace actformer::recording {

struct RunRecorderCounters {
  uint64_t frames = 0, messages = 0, write_errors = 0;
};

class RunRecorder final : public ego::FrameObserver {
 public:
  RunRecorder(uint32_t ego_id, std::vector<std::shared_ptr<ChannelSink>> sinks, ImageEncoding images = {});
  void on_frame(const ego::FrameResult& result, config::FrameRecord& record) override;
  RunRecorderCounters counters() const;

 private:
  void publish(const std::string& topic, const google::protobuf::Message& message, uint64_t stamp_ns);
  void publish_transforms(const ego::FrameResult& result, uint64_t stamp_ns);
  void publish_images(const ego::FrameResult& result, uint64_t stamp_ns);
  void publish_interest(const ego::FrameResult& result, uint64_t stamp_ns);

  uint32_t ego_id_;
  std::vector<std::shared_ptr<ChannelSink>> sinks_;  // owned here, borrowed by channels_
  MessageChannels channels_;
  ImageEncoding images_;
  uint64_t frames_ = 0, image_errors_ = 0;
  bool failure_logged_ = false;
};

}  // namespace actformer::recording
