#pragma once
// The named scenarios shipped with the project (sim_harness/scenarios/*.pbtxt,
// embedded at build time) and the one lookup every process uses: a name or
// a path to a .pbtxt file.

#include <string>
#include <vector>

#include "common/config/scenario_loader.h"

namespace actformer::sim {

inline constexpr const char* kDefaultScenario = "intersection";

std::vector<std::string> builtin_scenario_names();
// A built-in name ("intersection", "urban_grid", "highway_merge", "scale")
// or a file path; errors name the file and field.
Result<config::Scenario> load_scenario(const std::string& name_or_path);

}  // namespace actformer::sim
