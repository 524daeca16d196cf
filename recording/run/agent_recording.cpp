#include "recording/run/agent_recording.h"

#include "recording/run/recording_flags.h"

namespace actformer::recording {

void add_agent_recording_flags(CLI::App& app, AgentRecordingFlags& flags, bool with_format) {
  app.add_option("--agent-mcap", flags.sinks.mcap_path, "record this partner's own camera images and poses to this MCAP file");
  app.add_option("--agent-foxglove-ws", flags.sinks.ws_port, "serve this partner's own camera images and poses live (Foxglove WebSocket; 0: any port)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--agent-foxglove-host", flags.sinks.ws_host, "address the partner's live view binds");
  app.add_flag("--agent-record-at-capture", flags.at_capture,
               "write each frame as soon as it is captured, not once an ego published its detections of it (between frames)");
  if (with_format) add_recording_format_flags(app, flags.sinks.chunk_kb, flags.images);
}

Result<std::unique_ptr<AgentRecording>> AgentRecording::open(const AgentRecordingFlags& flags, uint32_t agent_id) {
  if (!flags.enabled()) return Status::invalid_argument("no --agent-mcap file or --agent-foxglove-ws port to record to");
  std::unique_ptr<AgentRecording> recording(new AgentRecording());
  auto sinks = RecordingSinks::open(flags.sinks, "agent_" + std::to_string(agent_id));
  if (!sinks.is_ok()) return sinks.status();
  recording->sinks_ = std::move(sinks).value();
  FrameWriterOptions writing{flags.images, /*background=*/true};
  writing.hold_until_done = !flags.at_capture;
  recording->recorder_ = std::make_unique<AgentRecorder>(agent_id, recording->sinks_.all(), writing);
  return recording;
}

AgentRecording::~AgentRecording() { (void)finish(); }

Status AgentRecording::finish() {
  recorder_->flush();
  return sinks_.close();
}

nlohmann::json AgentRecording::stats() const {
  return sinks_.stats(recorder_->counters());
}

}  // namespace actformer::recording
