#pragma once
// Where a world's run stands, kept in a file (--progress) so that a
// restarted world resumes the run instead of starting another: after every
// frame the world writes the run id and the next frame to publish. A world
// started with that file present takes both over: it keeps the run id (so
// the FrameDones already sent, transient-local, still count, and every node
// sees one run whose frame ids never repeat: the world feed ticks a frame of
// a run once) and publishes from the next frame. The file is written whole
// (write_whole_file); a malformed one is refused, naming it.

#include <cstdint>
#include <optional>
#include <string>

#include "common/core/status.h"

namespace actformer::sim {

struct WorldProgress {
  uint64_t run_id = 0;
  uint64_t next_frame = 0;
};

// The progress in `path`; nullopt when there is no such file.
Result<std::optional<WorldProgress>> read_world_progress(const std::string& path);
Status write_world_progress(const std::string& path, const WorldProgress& progress);

// Where this world starts: resumed from `progress_path` when it holds a run
// (an explicit start_frame wins over its next frame), else a fresh run (id
// `fresh_run_id`) at start_frame (default 0).
Result<WorldProgress> world_start(const std::string& progress_path, std::optional<uint64_t> start_frame, uint64_t fresh_run_id);

}  // namespace actformer::sim
