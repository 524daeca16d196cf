#include "recording/run/agent_recording.h"

#include "recording/mcap/mcap_writer.h"
#include "recording/run/recording_flags.h"

namespace actformer::recording {

void add_agent_recording_flags(CLI::App& app, AgentRecordingFlags& flags, bool with_format) {
  app.add_option("--agent-mcap", flags.mcap_path, "record this partner's own camera images and poses to this MCAP file");
  if (with_format) add_recording_format_flags(app, flags.chunk_kb, flags.images);
}

Result<std::unique_ptr<AgentRecording>> AgentRecording::open(const AgentRecordingFlags& flags, uint32_t agent_id) {
  if (!flags.enabled()) return Status::invalid_argument("no --agent-mcap file to record to");
  std::unique_ptr<AgentRecording> recording(new AgentRecording());
  McapWriterOptions options;
  options.chunk_size = static_cast<std::size_t>(flags.chunk_kb) * 1024;
  auto writer = McapWriter::open(flags.mcap_path, options);
  if (!writer.is_ok()) return writer.status();
  recording->mcap_ = std::move(writer).value();
  recording->recorder_ = std::make_unique<AgentRecorder>(agent_id, std::vector<std::shared_ptr<ChannelSink>>{recording->mcap_},
                                                         FrameWriterOptions{flags.images, /*background=*/true});
  return recording;
}

AgentRecording::~AgentRecording() { (void)finish(); }

Status AgentRecording::finish() {
  recorder_->flush();
  return mcap_->close();
}

nlohmann::json AgentRecording::stats() const {
  const RecordingCounters r = recorder_->counters();
  const McapWriterCounters& m = mcap_->counters();
  return {{"frames", r.frames},
          {"messages", r.messages},
          {"write_errors", r.write_errors},
          {"frames_dropped", r.frames_dropped},
          {"mcap", {{"messages", m.messages}, {"chunks", m.chunks}, {"bytes", m.bytes_written}}}};
}

}  // namespace actformer::recording
