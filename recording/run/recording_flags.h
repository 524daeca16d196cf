#pragma once
// The command line of a recording or a live view, shared by every program
// that can make one (actformer_ego; actformer_launch passes it on), and
// what it opens: an MCAP file at --mcap, a Foxglove WebSocket server at
// --foxglove-ws, both feeding one RunRecorder.
//
//   --mcap PATH              write the run's channels to PATH (run.mcap)
//   --mcap-chunk-kb K        close a chunk (written to disk at once) at K kB (1024)
//   --foxglove-ws PORT       serve them live (0: any free port, logged)
//   --foxglove-host HOST     the address it binds (default 127.0.0.1)
//   --foxglove-queue N       messages queued per viewer before the oldest go
//   --record-image-width W   recorded images at most W pixels wide (320)
//   --record-jpeg-quality Q  1..100 (75)

#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/core/status.h"
#include "recording/run/run_recorder.h"

namespace actformer::recording {

class McapWriter;
class FoxgloveServer;

struct RecordingFlags {
  std::string mcap_path;
  int chunk_kb = 1024;
  std::optional<int> ws_port;
  std::string ws_host = "127.0.0.1";
  int ws_queue = 256;
  ImageEncoding images;
  bool enabled() const { return !mcap_path.empty() || ws_port.has_value(); }
};

void add_recording_flags(CLI::App& app, RecordingFlags& flags);
// --mcap-chunk-kb, --record-image-width and --record-jpeg-quality alone:
// how a recording is written, shared by the ego's flags and a partner's
// (agent_recording.h; a vehicle process has them once, for both).
void add_recording_format_flags(CLI::App& app, int& chunk_kb, ImageEncoding& images);

// What a program holds while it records: the observer to run after the
// grader, and the sinks, closed (the file's summary written) by finish().
class RunRecording {
 public:
  // Opens the sinks the flags ask for; an error names the file or port.
  static Result<std::unique_ptr<RunRecording>> open(const RecordingFlags& flags, uint32_t ego_id);
  ~RunRecording();
  std::shared_ptr<RunRecorder> observer() const { return recorder_; }
  // Whether the sensors should keep their images (SensorSource::keep_images).
  bool wants_images() const { return wants_images_; }
  // Closes the MCAP file; the counters of the recorder and both sinks.
  Status finish();
  nlohmann::json stats() const;

 private:
  RunRecording() = default;
  std::shared_ptr<McapWriter> mcap_;
  std::shared_ptr<FoxgloveServer> server_;
  std::shared_ptr<RunRecorder> recorder_;
  bool wants_images_ = false;
};

}  // namespace actformer::recording
