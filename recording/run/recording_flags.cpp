#include "recording/run/recording_flags.h"


namespace actformer::recording {

void add_recording_flags(CLI::App& app, RecordingFlags& flags) {
  app.add_option("--mcap", flags.sinks.mcap_path, "record the run's channels to this MCAP file");
  app.add_option("--foxglove-ws", flags.sinks.ws_port, "serve the run's channels live over the Foxglove WebSocket protocol on this port (0: any)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--foxglove-host", flags.sinks.ws_host, "address the live view binds");
  app.add_option("--foxglove-queue", flags.sinks.ws_queue, "messages queued per viewer before the oldest are dropped")->check(CLI::Range(1, 1 << 20));
  add_recording_format_flags(app, flags.sinks.chunk_kb, flags.images);
}

void add_recording_format_flags(CLI::App& app, int& chunk_kb, ImageEncoding& images) {
  app.add_option("--mcap-chunk-kb", chunk_kb, "close an MCAP chunk (and write it to disk) at this many kB")->check(CLI::Range(1, 1 << 20));
  app.add_option("--record-image-width", images.max_width, "recorded camera images at most this wide (pixels)")->check(CLI::Range(16, 4096));
  app.add_option("--record-jpeg-quality", images.quality, "recorded camera images' JPEG quality")->check(CLI::Range(1, 100));
}

Result<std::unique_ptr<RunRecording>> RunRecording::open(const RecordingFlags& flags, uint32_t ego_id) {
  std::unique_ptr<RunRecording> recording(new RunRecording());
  auto sinks = RecordingSinks::open(flags.sinks, "ego_" + std::to_string(ego_id));
  if (!sinks.is_ok()) return sinks.status();
  recording->sinks_ = std::move(sinks).value();
  recording->recorder_ = std::make_shared<RunRecorder>(ego_id, recording->sinks_.all(), RunRecorderOptions{flags.images, /*background=*/true});
  return recording;
}

RunRecording::~RunRecording() { (void)finish(); }

Status RunRecording::finish() {
  recorder_->flush();
  return sinks_.close();
}

nlohmann::json RunRecording::stats() const {
  return sinks_.stats(recorder_->counters());
}

}  // namespace actformer::recording
