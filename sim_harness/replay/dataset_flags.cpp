#include "sim_harness/replay/dataset_flags.h"

#include "common/config/name_check.h"
#include "datasets/dataset_format.h"

namespace actformer::replay {

std::vector<std::string> DatasetFlags::to_args() const {
  std::vector<std::string> args = {"--dataset", dir, "--format", format};
  if (!collection.empty()) args.insert(args.end(), {"--collection", collection});
  if (!scene.empty()) args.insert(args.end(), {"--scene", scene});
  return args;
}

void add_dataset_flags(CLI::App& app, DatasetFlags& flags) {
  auto* dir = app.add_option("--dataset", flags.dir, "replay this recorded dataset (its root folder) instead of simulating");
  app.add_option("--format", flags.format, "the dataset's format: " + datasets::dataset_format_names())
      ->check(config::name_check(datasets::parse_dataset_format))
      ->needs(dir);
  app.add_option("--collection", flags.collection, "V2X-Sim: the tables' version folder (default v2.0-mini); OPV2V: the split (default test)")
      ->needs(dir);
  app.add_option("--scene", flags.scene, "V2X-Sim scene name (scene_5) or OPV2V scenario folder (default: the first)")->needs(dir);
  dir->needs(app.get_option("--format"));
}

}  // namespace actformer::replay
