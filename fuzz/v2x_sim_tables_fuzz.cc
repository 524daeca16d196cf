// The V2X-Sim reader's parsing on arbitrary tables: the input is the
// thirteen JSON tables in nuscenes_table_names() order, separated by NUL
// bytes (fewer pieces: the later tables are missing). Parse and check the
// tables, then index the scenes as if every image existed. An accepted
// dataset must give every indexed camera a valid calibration.

#include <cstdlib>
#include <string>
#include <vector>

#include "datasets/nuscenes_tables.h"
#include "datasets/v2x_sim_index.h"

using namespace actformer;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> pieces;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= input.size(); ++i) {
    if (i == input.size() || input[i] == '\0') {
      pieces.push_back(input.substr(start, i - start));
      start = i + 1;
    }
  }
  const std::vector<std::string>& names = datasets::nuscenes_table_names();
  auto tables = datasets::NuscenesTables::parse(
      [&](const std::string& table) -> Result<std::string> {
        for (std::size_t i = 0; i < names.size() && i < pieces.size(); ++i) {
          if (names[i] == table) return pieces[i];
        }
        return Status::not_found(table + " missing");
      },
      "fuzz/v2.0-mini");
  if (!tables.is_ok()) return 0;
  auto scenes = datasets::index_v2x_sim(*tables, "fuzz/v2.0-mini", [](const std::string&) { return true; });
  if (!scenes.is_ok()) return 0;
  for (const datasets::V2xSimSceneIndex& scene : *scenes) {
    if (scene.frames.size() != scene.scene.frame_count) std::abort();
    for (const datasets::V2xSimFrame& frame : scene.frames) {
      for (const datasets::V2xSimAgentFrame& agent : frame.agents) {
        if (agent.cameras.empty() || agent.agent == 0) std::abort();
        for (std::size_t sd : agent.cameras) {
          auto camera = datasets::camera_of_sample_data(*tables, sd, "fuzz/v2.0-mini");
          if (!camera.is_ok() || !camera->validate().is_ok()) std::abort();
        }
      }
    }
  }
  return 0;
}
