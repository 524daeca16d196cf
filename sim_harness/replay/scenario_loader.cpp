#include "sim_harness/replay/scenario_loader.h"

#include <spdlog/spdlog.h>

#include "sim_harness/replay/dataset_scene.h"
#include "sim_harness/scenarios/builtin_scenarios.h"

namespace actformer::replay {

std::function<Result<config::Scenario>(const std::string&)> scenario_loader(const DatasetFlags& dataset) {
  if (!dataset.enabled()) return [](const std::string& name) { return sim::load_scenario(name); };
  auto scene = DatasetScene::open(dataset);
  if (scene.is_ok()) spdlog::info("replaying {}", (*scene)->describe());
  return [scene](const std::string&) -> Result<config::Scenario> {
    if (!scene.is_ok()) return Status::invalid_argument("--dataset: " + scene.status().message());
    return (*scene)->scenario();
  };
}

}  // namespace actformer::replay
