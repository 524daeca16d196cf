#pragma once
// The costly half of recording a frame, shared by the ego's RunRecorder and
// a partner's AgentRecorder: a frame's messages, composed by the caller
// (small copies; images shared, not copied), are JPEG-encoded where they
// are images, serialized and written to every sink (MessageChannels), all
// stamped with the frame's stamp.
//
// With `background`, submit() hands the frame to the writer's own thread
// and returns at once, so the node's hot thread never waits for encoding or
// I/O: at most max_pending frames wait there, and a frame beyond that is
// dropped and counted (frames_dropped). flush() waits until every frame
// handed over is written. With background_idle the writer's thread runs
// at idle priority (common/core/idle_thread.h), so encoding takes the CPU
// the node's threads leave rather than a share of their frame; when the
// machine leaves it too little and catch_up_at frames wait, it runs at
// normal priority until at most one waits (counted as priority_raised), so
// a busy machine costs the recording no frames, and a process killed on
// one loses at most the few frames still waiting. Without
// `background`, submit() writes before it returns.
// With hold_until_done (a partner's recorder), a frame waits until an ego
// is done with it, so that its encoding does not compete with the frame
// in flight: once frame_done() was called (an ego published its
// Detections; with no ego, none come, and frames go at once), a frame
// submitted is held until frame_done(f) for f >= its frame_id, the next
// frame's submit (counted: written_before_done) or flush(). One frame at
// most is held.
// An image that cannot be encoded and a write a sink refuses are counted
// (write_errors) and the first is logged; recording goes on. An image no
// sink wants (MessageChannels::wanted: only live views, none watching it)
// is not encoded at all, and counted (images_unwatched).

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <google/protobuf/message.h>
#include <opencv2/core.hpp>

#include "common/core/worker.h"
#include "recording/channel_sink.h"
#include "recording/run/camera_images.h"
#include "recording/run/message_channels.h"

namespace actformer::recording {

// One message of a frame: a composed one, or an image still to encode as a
// CompressedImage in frame image_frame.
struct RecordedItem {
  std::string topic;
  std::shared_ptr<google::protobuf::Message> message;
  cv::Mat image;
  std::string image_frame;
};

struct RecordedFrame {
  uint64_t frame_id = 0;
  uint64_t stamp_ns = 0;
  std::vector<RecordedItem> items;
};

struct RecordingCounters {
  uint64_t frames = 0, messages = 0, write_errors = 0, frames_dropped = 0;
  uint64_t images_unwatched = 0;  // not encoded: no sink wanted them (a live view nobody watched)
  uint64_t priority_raised = 0;   // times the writer fell behind and ran at normal priority
  uint64_t held_until_done = 0;      // frames held, then let go by frame_done
  uint64_t written_before_done = 0;  // held frames let go by the next frame, not by frame_done
};

struct FrameWriterOptions {
  ImageEncoding images;
  bool background = false;
  std::size_t max_pending = 16;  // frames; a pending frame holds its camera images
  bool background_idle = true;  // false: the process's priority
  std::size_t catch_up_at = 3;  // frames waiting (one written, two more) that raise an idle writer's priority
  bool hold_until_done = false;  // background only: hold a frame until frame_done (above)
};

class FrameWriter {
 public:
  FrameWriter(std::vector<std::shared_ptr<ChannelSink>> sinks, FrameWriterOptions options);
  ~FrameWriter();  // flushes
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  void submit(std::shared_ptr<const RecordedFrame> frame);
  // The run is done with frames up to frame_id (any thread).
  void frame_done(uint64_t frame_id);
  // Returns once every frame handed over so far (a held one too) is written.
  void flush();
  RecordingCounters counters() const;

 private:
  void enqueue(std::shared_ptr<const RecordedFrame> frame);  // to the writer's thread, or dropped
  void write(const RecordedFrame& frame);  // the writer's thread (or the caller's)
  void keep_up();                          // the writer's thread: its priority for the queue it has
  void publish(const std::string& topic, const google::protobuf::Message& message, uint64_t stamp_ns);
  bool publish_image(const RecordedItem& item, uint64_t stamp_ns);  // false: the image could not be encoded

  std::vector<std::shared_ptr<ChannelSink>> sinks_;  // owned here, borrowed by channels_
  MessageChannels channels_;                         // write() only
  FrameWriterOptions options_;
  // Counters the caller reads while the writer's thread writes; messages
  // and write errors are channels_' as of the last frame written.
  std::atomic<uint64_t> frames_{0}, image_errors_{0}, dropped_{0}, messages_{0}, write_errors_{0}, images_unwatched_{0}, raised_{0};
  bool idle_ = false;  // keep_up only: the writer's thread runs at idle priority
  bool failure_logged_ = false;  // write() only
  std::atomic<std::size_t> pending_{0};
  // hold_until_done: the frame held, whether frame_done was called, the newest frame done.
  std::mutex hold_mutex_;
  std::shared_ptr<const RecordedFrame> held_;
  bool saw_done_ = false;
  uint64_t last_done_ = 0;
  std::atomic<uint64_t> held_until_done_{0}, written_before_done_{0};
  std::unique_ptr<Worker> worker_;  // last: stops first
};

}  // namespace actformer::recording
