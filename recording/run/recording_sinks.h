#pragma once
// The sinks a recording feeds, opened from flags: an MCAP file and a live
// Foxglove WebSocket view, either or both. Shared by the ego's recording
// (recording_flags.h) and a partner's (agent_recording.h).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/core/status.h"
#include "recording/channel_sink.h"
#include "recording/run/frame_writer.h"

namespace actformer::recording {

class McapWriter;
class FoxgloveServer;

struct SinkFlags {
  std::string mcap_path;      // empty: no file
  int chunk_kb = 1024;
  std::optional<int> ws_port;  // none: no live view; 0: any free port
  std::string ws_host = "127.0.0.1";
  int ws_queue = 256;
  bool any() const { return !mcap_path.empty() || ws_port.has_value(); }
};

class RecordingSinks {
 public:
  // Opens what the flags ask for; an error names the file or the port.
  // `whose` names the live view in the log line ("ego_0", "agent_2").
  static Result<RecordingSinks> open(const SinkFlags& flags, const std::string& whose);
  std::vector<std::shared_ptr<ChannelSink>> all() const;
  // Closes the file (its summary written); idempotent; ok without one.
  Status close();
  // The recording's stats: the writer's counters (frames, messages, write
  // errors, frames dropped, images no sink wanted, priority raised), then
  // "mcap" (messages, chunks, bytes) and "foxglove_ws" (port, clients,
  // sent, dropped, protocol errors, refused handshakes), where open.
  nlohmann::json stats(const RecordingCounters& writer) const;

 private:
  std::shared_ptr<McapWriter> mcap_;
  std::shared_ptr<FoxgloveServer> server_;
};

}  // namespace actformer::recording
