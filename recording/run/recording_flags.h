#pragma once
// The command line of a recording or a live view, shared by every program
// that can make one (actformer_ego; actformer_launch passes it on), and
// what it opens (recording_sinks.h): an MCAP file at --mcap, a Foxglove
// WebSocket server at --foxglove-ws, both feeding one RunRecorder.
//
//   --mcap PATH              write the run's channels to PATH (run.mcap)
//   --mcap-chunk-kb K        close a chunk (written to disk at once) at K kB (1024)
//   --foxglove-ws PORT       serve them live (0: any free port, logged)
//   --foxglove-host HOST     the address it binds (default 127.0.0.1)
//   --foxglove-queue N       messages queued per viewer before the oldest go
//   --record-image-width W   recorded images at most W pixels wide (240)
//   --record-jpeg-quality Q  1..100 (75)

#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/core/status.h"
#include "recording/run/recording_sinks.h"
#include "recording/run/run_recorder.h"

namespace actformer::recording {

struct RecordingFlags {
  SinkFlags sinks;
  ImageEncoding images;
  bool enabled() const { return sinks.any(); }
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
  // Closes the MCAP file; the counters of the recorder and both sinks.
  Status finish();
  nlohmann::json stats() const;

 private:
  RunRecording() = default;
  RecordingSinks sinks_;
  std::shared_ptr<RunRecorder> recorder_;
};

}  // namespace actformer::recording
