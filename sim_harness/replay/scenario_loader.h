#pragma once
// The scenario a launcher plans with: a built-in or .pbtxt scenario by
// name, or with --dataset the scene's derived scenario (dataset_scene.h),
// whatever name is asked for (the launcher's --scenario is then unused).

#include <functional>
#include <string>

#include "actformer/config/scenario.pb.h"
#include "common/core/status.h"
#include "sim_harness/replay/dataset_flags.h"

namespace actformer::replay {

std::function<Result<config::Scenario>(const std::string&)> scenario_loader(const DatasetFlags& dataset);

}  // namespace actformer::replay
