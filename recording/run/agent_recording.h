#pragma once
// The command line of a partner recording itself, and what it opens
// (recording_sinks.h), fed by an AgentRecorder (actformer_agent and
// actformer_vehicle): an MCAP file at --agent-mcap (actformer_launch --mcap
// passes <run>/agent_K.mcap and merges the files into each ego's run.mcap
// when the run ends), and a live view at --agent-foxglove-ws
// (actformer_launch --foxglove-ws PORT passes PORT + 100 + K).
//
//   --agent-mcap PATH        write the partner's own cameras and poses to PATH
//   --agent-foxglove-ws PORT serve them live (0: any free port, logged)
//   --agent-foxglove-host H  the address it binds (default 127.0.0.1)
//   --agent-record-at-capture  write each frame as soon as it is captured,
//                            not once an ego published its Detections of it
//   --mcap-chunk-kb, --record-image-width, --record-jpeg-quality: as the
//                            ego's (recording_flags.h); a vehicle process
//                            has them once, from its ego's flags.

#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/core/status.h"
#include "recording/run/agent_recorder.h"
#include "recording/run/recording_sinks.h"

namespace actformer::recording {

struct AgentRecordingFlags {
  SinkFlags sinks;
  ImageEncoding images;
  bool at_capture = false;  // else held until an ego is done with the frame (frame_done)
  bool enabled() const { return sinks.any(); }
};

// --agent-mcap and --agent-foxglove-*, and with `with_format` the format flags too.
void add_agent_recording_flags(CLI::App& app, AgentRecordingFlags& flags, bool with_format);

class AgentRecording {
 public:
  // Opens the sinks; an error names the file or the port.
  static Result<std::unique_ptr<AgentRecording>> open(const AgentRecordingFlags& flags, uint32_t agent_id);
  ~AgentRecording();
  // For AgentOptions::on_captured (the perception thread).
  void on_frame(const vehicle::FrameTick& tick, const vehicle::FrameFeatures& frame) { recorder_->on_frame(tick, frame); }
  // An ego published its Detections of frame_id (any thread): a frame is
  // encoded and written once an ego is done with it, between frames, not
  // while the egos wait for this partner's answers or fuse them
  // (frame_writer.h, hold_until_done).
  void frame_done(uint64_t frame_id) { recorder_->frame_done(frame_id); }
  // Writes what is queued and closes the file, if any (its summary written); idempotent.
  Status finish();
  // frames, messages, write errors, frames dropped, images unwatched, priority raised, held until done, written before done, and the sinks' counters.
  nlohmann::json stats() const;

 private:
  AgentRecording() = default;
  RecordingSinks sinks_;
  std::unique_ptr<AgentRecorder> recorder_;
};

}  // namespace actformer::recording
