#include "sim_harness/world_server/world_progress.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/core/whole_file.h"

namespace actformer::sim {

Result<std::optional<WorldProgress>> read_world_progress(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) return std::optional<WorldProgress>{};
  std::ifstream in(path);
  std::string run_key, frame_key, rest;
  WorldProgress p;
  if (!(in >> run_key >> p.run_id >> frame_key >> p.next_frame) || run_key != "run_id" || frame_key != "next_frame" || (in >> rest)) {
    return Status::invalid_argument(path + ": not a world progress file (expected 'run_id N' and 'next_frame N')");
  }
  return std::optional<WorldProgress>(p);
}

Status write_world_progress(const std::string& path, const WorldProgress& progress) {
  return write_whole_file(path, "run_id " + std::to_string(progress.run_id) + "\nnext_frame " + std::to_string(progress.next_frame) + "\n");
}

Result<WorldProgress> world_start(const std::string& progress_path, std::optional<uint64_t> start_frame, uint64_t fresh_run_id) {
  WorldProgress start{fresh_run_id, start_frame.value_or(0)};
  if (progress_path.empty()) return start;
  auto saved = read_world_progress(progress_path);
  if (!saved.is_ok()) return saved.status();
  if (!saved->has_value()) return start;
  start.run_id = (*saved)->run_id;
  start.next_frame = start_frame.value_or((*saved)->next_frame);
  return start;
}

}  // namespace actformer::sim
