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
//
// The frame's messages are composed on the caller's thread (small copies;
// images are shared, not copied). With `background`, the costly part (JPEG
// encoding, serializing, the sinks' writes) runs on the recorder's own
// thread, so the ego's frame does not wait for it: at most max_pending
// frames wait there, and a frame beyond that is dropped and counted. flush()
// waits until every frame handed over is written. Without it, on_frame
// writes before it returns.

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include <google/protobuf/message.h>
#include <opencv2/core.hpp>

#include "common/core/worker.h"
#include "ego/frame_observer.h"
#include "recording/channel_sink.h"
#include "recording/run/camera_images.h"
#include "recording/run/message_channels.h"

namespace actformer::recording {

struct RunRecorderCounters {
  uint64_t frames = 0, messages = 0, write_errors = 0, frames_dropped = 0;
};

struct RunRecorderOptions {
  ImageEncoding images;
  bool background = false;
  std::size_t max_pending = 4;
};

class RunRecorder final : public ego::FrameObserver {
 public:
  RunRecorder(uint32_t ego_id, std::vector<std::shared_ptr<ChannelSink>> sinks, RunRecorderOptions options = {});
  ~RunRecorder() override;
  void on_frame(const ego::FrameResult& result, config::FrameRecord& record) override;
  // Returns once every frame handed over so far is written.
  void flush();
  RunRecorderCounters counters() const;

 private:
  // One message of a frame: a composed one, or an image still to encode.
  struct Item {
    std::string topic;
    std::shared_ptr<google::protobuf::Message> message;
    cv::Mat image;
    std::string image_frame;
  };
  struct Frame {
    uint64_t stamp_ns = 0;
    std::vector<Item> items;
  };

  Frame compose(const ego::FrameResult& result, const config::FrameRecord& record) const;
  void add_transforms(const ego::FrameResult& result, Frame& frame) const;
  void add_images(const ego::FrameResult& result, Frame& frame) const;
  void add_interest(const ego::FrameResult& result, Frame& frame) const;
  void write(const Frame& frame);  // the recorder's thread (or the caller's)
  void publish(const std::string& topic, const google::protobuf::Message& message, uint64_t stamp_ns);

  uint32_t ego_id_;
  std::vector<std::shared_ptr<ChannelSink>> sinks_;  // owned here, borrowed by channels_
  MessageChannels channels_;                         // write() only
  RunRecorderOptions options_;
  // Counters the caller reads while the recorder's thread writes; messages
  // and write errors are channels_' as of the last frame written.
  std::atomic<uint64_t> frames_{0}, image_errors_{0}, dropped_{0}, messages_{0}, write_errors_{0};
  bool failure_logged_ = false;  // write() only
  std::atomic<std::size_t> pending_{0};
  std::unique_ptr<Worker> worker_;  // last: stops first
};

}  // namespace actformer::recording
