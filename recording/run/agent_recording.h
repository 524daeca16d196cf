#pragma once
// The command line of a partner recording itself, and what it opens: an
// MCAP file at --agent-mcap fed by an AgentRecorder (actformer_agent and
// actformer_vehicle; actformer_launch --mcap passes <run>/agent_K.mcap and
// merges the files into each ego's run.mcap when the run ends).
//
//   --agent-mcap PATH        write the partner's own cameras and poses to PATH
//   --mcap-chunk-kb, --record-image-width, --record-jpeg-quality: as the
//                            ego's (recording_flags.h); a vehicle process
//                            has them once, from its ego's flags.

#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/core/status.h"
#include "recording/run/agent_recorder.h"

namespace actformer::recording {

class McapWriter;

struct AgentRecordingFlags {
  std::string mcap_path;
  int chunk_kb = 1024;
  ImageEncoding images;
  bool enabled() const { return !mcap_path.empty(); }
};

// --agent-mcap, and with `with_format` the format flags too.
void add_agent_recording_flags(CLI::App& app, AgentRecordingFlags& flags, bool with_format);

class AgentRecording {
 public:
  // Opens the file; an error names it.
  static Result<std::unique_ptr<AgentRecording>> open(const AgentRecordingFlags& flags, uint32_t agent_id);
  ~AgentRecording();
  // For AgentOptions::on_captured (the perception thread).
  void on_frame(const vehicle::FrameTick& tick, const vehicle::FrameFeatures& frame) { recorder_->on_frame(tick, frame); }
  // Writes what is queued and closes the file (its summary written); idempotent.
  Status finish();
  // frames, messages, write errors, frames dropped, and the file's chunks and bytes.
  nlohmann::json stats() const;

 private:
  AgentRecording() = default;
  std::shared_ptr<McapWriter> mcap_;
  std::unique_ptr<AgentRecorder> recorder_;
};

}  // namespace actformer::recording
