#pragma once
// One recording per ego: with --mcap, each ego writes its own channels to
// its run.mcap (vehicle_roles.h: <run>/run.mcap for ego 0) and each
// partner its own cameras and poses to <run>/agent_K.mcap (recording/run/
// agent_recording.h). When the run has ended well, every ego's run.mcap
// gains the channels of the partners it asks (every vehicle with an agent
// role but itself), merged in log-time order (recording/mcap/mcap_merge.h:
// the stamps are the world's frame stamps on both sides, so a frame's
// messages line up), and the agent files are removed once every merge
// has succeeded.
//
// A merge that fails (a bad file: the error names it and the byte) leaves
// every file as it was; it is logged and reported, and the run goes on. A
// partner file that is missing (the partner never recorded) or truncated
// (it was killed) is reported and counted; a truncated one gives its whole
// chunks. A run that fails is not merged: its files stay as the processes
// left them, each readable up to its last complete chunk.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim_harness/launcher/launcher.h"

namespace actformer::launcher {

// Where partner `agent_id` records itself: <run>/agent_K.mcap.
std::string agent_mcap_path(const std::string& run_dir, uint32_t agent_id);
// Where partner `agent_id` serves its own cameras live when the egos serve
// theirs from `port` on (ego number i at port + i): port + 100 + K.
inline constexpr int kAgentLiveViewOffset = 100;
inline int agent_live_view_port(int port, uint32_t agent_id) { return port + kAgentLiveViewOffset + static_cast<int>(agent_id); }

// The recording format flags (--record-image-width, --record-jpeg-quality,
// --mcap-chunk-kb, as "--flag=value" or "--flag value") among an ego's
// arguments: a partner alone in its process is given the same.
std::vector<std::string> recording_format_args(const std::vector<std::string>& ego_args);

// Merges the partners' files into each ego's; for the summary: per ego the
// file, its bytes and messages, the partners merged, missing and
// truncated, and any error ("errors" counts them).
nlohmann::json merge_run_recordings(const RunSpec& spec);

}  // namespace actformer::launcher
