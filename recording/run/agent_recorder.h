#pragma once
// A partner recording itself: each frame it captured as channels
// (frame_names.h) on every sink it was given, stamped with the frame's
// tick stamp (the world's capture time, the stamp the ego's channels of
// the same frame carry, so the files merge time-aligned):
//   /agent_K/tf               world -> agent_K_own (its pose as captured)
//                             and agent_K_own -> agent_K_own/<camera>;
//   /agent_K/camera/<name>    its cameras' images (when its sensors keep
//                             them: SensorSource::keep_images), downscaled
//                             and JPEG-encoded, frame agent_K_own/<name>.
// Composing shares the images and copies the poses; the encoding and the
// writes run on a FrameWriter's own thread (bounded: a frame beyond
// max_pending is dropped and counted), so the agent's perception thread,
// which calls on_frame, never waits for them. With hold_until_done, a frame
// is written once an ego is done with it (frame_done: its Detections).

#include <cstdint>
#include <memory>
#include <vector>

#include "common/vehicle/camera_features.h"
#include "common/vehicle/sensor_source.h"
#include "recording/channel_sink.h"
#include "recording/run/frame_writer.h"

namespace actformer::recording {

class AgentRecorder {
 public:
  // options.background is forced on: the agent's hot thread must not encode.
  AgentRecorder(uint32_t agent_id, std::vector<std::shared_ptr<ChannelSink>> sinks, FrameWriterOptions options = {});
  void on_frame(const vehicle::FrameTick& tick, const vehicle::FrameFeatures& frame);
  // The run is done with frames up to frame_id (FrameWriterOptions::hold_until_done).
  void frame_done(uint64_t frame_id) { writer_.frame_done(frame_id); }
  // Returns once every frame handed over so far is written.
  void flush() { writer_.flush(); }
  RecordingCounters counters() const { return writer_.counters(); }

 private:
  uint32_t agent_id_;
  FrameWriter writer_;
};

}  // namespace actformer::recording
