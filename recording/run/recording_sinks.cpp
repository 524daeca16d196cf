#include "recording/run/recording_sinks.h"

#include <spdlog/spdlog.h>

#include "recording/foxglove_ws/foxglove_server.h"
#include "recording/mcap/mcap_writer.h"

namespace actformer::recording {

Result<RecordingSinks> RecordingSinks::open(const SinkFlags& flags, const std::string& whose) {
  RecordingSinks sinks;
  if (!flags.mcap_path.empty()) {
    McapWriterOptions options;
    options.chunk_size = static_cast<std::size_t>(flags.chunk_kb) * 1024;
    auto writer = McapWriter::open(flags.mcap_path, options);
    if (!writer.is_ok()) return writer.status();
    sinks.mcap_ = std::move(writer).value();
  }
  if (flags.ws_port) {
    FoxgloveServerOptions options;
    options.host = flags.ws_host;
    options.port = static_cast<uint16_t>(*flags.ws_port);
    options.queue_messages = static_cast<std::size_t>(flags.ws_queue);
    auto server = FoxgloveServer::start(options);
    if (!server.is_ok()) return server.status();
    sinks.server_ = std::move(server).value();
    spdlog::info("foxglove: {}'s live view on ws://{}:{}", whose, flags.ws_host, sinks.server_->port());
  }
  return sinks;
}

std::vector<std::shared_ptr<ChannelSink>> RecordingSinks::all() const {
  std::vector<std::shared_ptr<ChannelSink>> out;
  if (mcap_) out.push_back(mcap_);
  if (server_) out.push_back(server_);
  return out;
}

Status RecordingSinks::close() { return mcap_ ? mcap_->close() : Status::ok(); }

nlohmann::json RecordingSinks::stats(const RecordingCounters& writer) const {
  nlohmann::json out = {{"frames", writer.frames},
                        {"messages", writer.messages},
                        {"write_errors", writer.write_errors},
                        {"frames_dropped", writer.frames_dropped},
                        {"images_unwatched", writer.images_unwatched},
                        {"priority_raised", writer.priority_raised},
                        {"held_until_done", writer.held_until_done},
                        {"written_before_done", writer.written_before_done}};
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
