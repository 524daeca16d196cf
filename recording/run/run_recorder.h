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
// images are shared, not copied) and handed to a FrameWriter: with
// `background`, the costly part (JPEG encoding, serializing, the sinks'
// writes) runs on its own thread, so the ego's frame does not wait for it
// (at most max_pending frames wait; one beyond that is dropped and
// counted). flush() waits until every frame handed over is written.

#include <memory>
#include <vector>

#include "ego/frame_observer.h"
#include "recording/channel_sink.h"
#include "recording/run/frame_writer.h"

namespace actformer::recording {

using RunRecorderCounters = RecordingCounters;
using RunRecorderOptions = FrameWriterOptions;

class RunRecorder final : public ego::FrameObserver {
 public:
  RunRecorder(uint32_t ego_id, std::vector<std::shared_ptr<ChannelSink>> sinks, RunRecorderOptions options = {});
  ~RunRecorder() override;
  void on_frame(const ego::FrameResult& result, config::FrameRecord& record) override;
  // Returns once every frame handed over so far is written.
  void flush();
  RunRecorderCounters counters() const;

 private:
  RecordedFrame compose(const ego::FrameResult& result, const config::FrameRecord& record) const;
  void add_transforms(const ego::FrameResult& result, RecordedFrame& frame) const;
  void add_images(const ego::FrameResult& result, RecordedFrame& frame) const;
  void add_interest(const ego::FrameResult& result, RecordedFrame& frame) const;

  uint32_t ego_id_;
  FrameWriter writer_;
};

}  // namespace actformer::recording
