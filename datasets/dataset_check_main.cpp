// actformer_dataset_check: opens a recorded dataset as the readers do
// (every table or frame file checked, every image's presence), lists its
// scenes and agents, then reads and decodes every camera frame of one scene
// (or all) and prints what that costs per frame. Run it on a download
// before replaying it; errors name the file and the field.
//
//   actformer_dataset_check --format v2x-sim --dataset /data/V2X-Sim-2.0 --collection v1.0-mini [--scene scene_5]
//   actformer_dataset_check --format opv2v --dataset /data/OPV2V --collection test --scene 2021_08_18_19_48_05

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "common/core/stopwatch.h"
#include "datasets/open_dataset.h"

int main(int argc, char** argv) {
  using namespace actformer;
  CLI::App app{"Check a V2X-Sim 2.0 or OPV2V dataset and time reading its camera frames"};
  std::string format, root, collection, scene;
  bool list_only = false;
  app.add_option("--format", format, "dataset format: " + datasets::dataset_format_names())->required();
  app.add_option("--dataset", root, "the dataset's root folder")->required();
  app.add_option("--collection", collection, "V2X-Sim: the tables' version folder (default v2.0-mini); OPV2V: the split (default test)");
  app.add_option("--scene", scene, "only this scene (V2X-Sim scene name, OPV2V scenario folder)");
  app.add_flag("--list", list_only, "only list the scenes, do not read images");
  CLI11_PARSE(app, argc, argv);

  auto parsed = datasets::parse_dataset_format(format);
  if (!parsed.is_ok()) {
    spdlog::error("--format: {}", parsed.status().message());
    return 2;
  }
  if (collection.empty()) collection = datasets::default_collection(*parsed);
  Stopwatch open_watch;
  auto dataset = datasets::open_recorded_dataset(*parsed, root, collection, scene);
  if (!dataset.is_ok()) {
    spdlog::error("{}", dataset.status().message());
    return 1;
  }
  std::printf("opened %s %s/%s in %.0f ms: %zu scenes\n", datasets::name_of(*parsed), root.c_str(), collection.c_str(), open_watch.elapsed(),
              (*dataset)->scenes().size());
  for (std::size_t s = 0; s < (*dataset)->scenes().size(); ++s) {
    const datasets::RecordedScene& info = (*dataset)->scenes()[s];
    if (!scene.empty() && info.name != scene) continue;
    std::printf("  %s: %zu frames, %zu agents\n", info.name.c_str(), info.frame_count, info.agents.size());
    if (list_only) continue;
    double read_ms = 0;
    std::size_t images = 0, boxes = 0;
    for (std::size_t f = 0; f < info.frame_count; ++f) {
      for (uint32_t agent : info.agents) {
        Stopwatch watch;
        auto frame = (*dataset)->camera_frame(s, f, agent);
        read_ms += watch.elapsed();
        if (!frame.is_ok()) {
          spdlog::error("{}", frame.status().message());
          return 1;
        }
        images += frame->cameras.size();
      }
      auto annotations = (*dataset)->annotations(s, f);
      if (!annotations.is_ok()) {
        spdlog::error("{}", annotations.status().message());
        return 1;
      }
      boxes += annotations->size();
    }
    const double frames = static_cast<double>(std::max<std::size_t>(info.frame_count, 1));
    std::printf("    read and decoded %zu images: %.1f ms a frame (all agents), %.2f ms an image; %zu boxes\n", images, read_ms / frames,
                images ? read_ms / static_cast<double>(images) : 0.0, boxes);
  }
  return 0;
}
