#include "sim_harness/scenarios/builtin_scenarios.h"

#include <map>

namespace actformer::sim {

// Defined in the generated builtin_scenarios_data.cpp.
extern const std::map<std::string, std::string>& builtin_scenario_texts();

std::vector<std::string> builtin_scenario_names() {
  std::vector<std::string> names;
  for (const auto& [name, text] : builtin_scenario_texts()) names.push_back(name);
  return names;
}

Result<config::Scenario> load_scenario(const std::string& name_or_path) {
  const auto& texts = builtin_scenario_texts();
  if (const auto it = texts.find(name_or_path); it != texts.end()) {
    return config::parse_scenario(it->second, name_or_path + ".pbtxt (built in)");
  }
  return config::load_scenario_file(name_or_path);
}

}  // namespace actformer::sim
