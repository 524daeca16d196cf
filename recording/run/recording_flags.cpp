#include "recording/run/recording_flags.h"

#include <spdlog/spdlog.h>

#include "recording/foxglove_ws/foxglove_server.h"
#include "recording/mcap/mcap_writer.h"

namespace actformer::recording {

void add_recording_flags(CLI::App& app, RecordingFlags& flags) {
  app.add_option("--mcap", flags.mcap_path, "record the run's channels to this MCAP file");
  app.add_option("--foxglove-ws", flags.ws_port, "serve the run's channels live over the Foxglove WebSocket protocol on this port (0: any)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--foxglove-host", flags.ws_host, "address the live view binds");
  app.add_option("--foxglove-queue", flags.ws_queue, "messages queued per viewer before the oldest are dropped")->check(CLI::Range(1, 1 << 20));
  add_recording_format_flags(app, flags.chunk_kb, flags.images);
}

void add_recording_format_flags(CLI::App& app, int& chunk_kb, ImageEncoding& images) {
  app.add_option("--mcap-chunk-kb", chunk_kb, "close an MCAP chunk (and write it to disk) at this many kB")->check(CLI::Range(1, 1 << 20));
  app.add_option("--record-image-width", images.max_width, "recorded camera images at most this wide (pixels)")->check(CLI::Range(16, 4096));
  app.add_option("--record-jpeg-quality", images.quality, "recorded camera images' JPEG quality")->check(CLI::Range(1, 100));
}

Result<std::unique_ptr<RunRecording>> RunRecording::open(const RecordingFlags& flags, uint32_t ego_id) {
  std::unique_ptr<RunRecording> recording(new RunRecording());
  std::vector<std::shared_ptr<ChannelSink>> sinks;
  if (!flags.mcap_path.empty()) {
    McapWriterOptions options;
    options.chunk_size = static_cast<std::size_t>(flags.chunk_kb) * 1024;
    auto writer = McapWriter::open(flags.mcap_path, options);
    if (!writer.is_ok()) return writer.status();
    recording->mcap_ = std::move(writer).value();
    sinks.push_back(recording->mcap_);
  }
  if (flags.ws_port) {
    FoxgloveServerOptions options;
    options.host = flags.ws_host;
    options.port = static_cast<uint16_t>(*flags.ws_port);
    options.queue_messages = static_cast<std::size_t>(flags.ws_queue);
    auto server = FoxgloveServer::start(options);
    if (!server.is_ok()) return server.status();
    recording->server_ = std::move(server).value();
    spdlog::info("foxglove: live view on ws://{}:{}", flags.ws_host, recording->server_->port());
    sinks.push_back(recording->server_);
  }
  recording->wants_images_ = !sinks.empty();
  recording->recorder_ = std::make_shared<RunRecorder>(ego_id, std::move(sinks), RunRecorderOptions{flags.images, /*background=*/true});
  return recording;
}

RunRecording::~RunRecording() { (void)finish(); }

Status RunRecording::finish() {
  recorder_->flush();
  return mcap_ ? mcap_->close() : Status::ok();
}

nlohmann::json RunRecording::stats() const {
  const RunRecorderCounters r = recorder_->counters();
  nlohmann::json out = {{"frames", r.frames}, {"messages", r.messages}, {"write_errors", r.write_errors}, {"frames_dropped", r.frames_dropped}};
  if (mcap_) {
    const McapWriterCounters& m = mcap_->counters();
    out["mcap"] = {{"messages", m.messages}, {"chunks", m.chunks}, {"bytes", m.bytes_written}};
  }
  if (server_) {
    const auto c = server_->counters();
    out["foxglove_ws"] = {{"port", server_->port()}, {"clients", c.clients_connected}, {"sent", c.messages_sent}, {"dropped", c.messages_dropped},
                          {"protocol_errors", c.protocol_errors}, {"handshakes_refused", c.handshakes_refused}};
  }
  return out;
}

}  // namespace actformer::recording
