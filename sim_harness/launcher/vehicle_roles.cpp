#include "sim_harness/launcher/vehicle_roles.h"

#include <algorithm>

#include "common/core/comma_list.h"
#include "common/pubsub/messages.h"

namespace actformer::launcher {

std::vector<VehicleRole> vehicle_roles(int cars, const std::vector<uint32_t>& egos, config::RunMode mode) {
  std::vector<VehicleRole> roles;
  for (int k = 0; k < cars; ++k) {
    VehicleRole v{static_cast<uint32_t>(k), false, false};
    v.ego = std::find(egos.begin(), egos.end(), v.id) != egos.end();
    const bool asked = std::any_of(egos.begin(), egos.end(), [&v](uint32_t e) { return e != v.id; });
    v.agent = asked && mode != config::MODE_SINGLE;
    if (v.ego || v.agent) roles.push_back(v);
  }
  return roles;
}

std::vector<VehicleRole> process_roles(const std::vector<VehicleRole>& vehicles, bool separate_roles) {
  std::vector<VehicleRole> processes;
  for (const VehicleRole& v : vehicles) {
    if (!(separate_roles && v.ego && v.agent)) {
      processes.push_back(v);
      continue;
    }
    processes.push_back({v.id, false, true});
    processes.push_back({v.id, true, false});
  }
  return processes;
}

std::string child_name(const VehicleRole& v) {
  const std::string k = std::to_string(v.id);
  if (v.ego && v.agent) return "vehicle_" + k;
  if (v.ego) return v.id == 0 ? "ego" : "ego_" + k;
  return "agent_" + k;
}

std::vector<std::string> node_names(const VehicleRole& v) {
  std::vector<std::string> names;
  if (v.agent) names.push_back(pubsub::agent_node_name(v.id));
  if (v.ego) names.push_back(pubsub::ego_node_name(v.id));
  return names;
}

std::string fault_node_of(const VehicleRole& v) { return v.agent ? pubsub::agent_node_name(v.id) : pubsub::ego_node_name(v.id); }

std::string ego_output_dir(const std::string& run_dir, uint32_t ego_id) {
  return ego_id == 0 ? run_dir : run_dir + "/" + pubsub::ego_node_name(ego_id);
}

Result<std::vector<uint32_t>> parse_egos(const std::string& text, int cars) {
  std::vector<uint32_t> egos;
  if (text == "all") {
    for (int k = 0; k < cars; ++k) egos.push_back(static_cast<uint32_t>(k));
    return egos;
  }
  if (text == "none") return egos;
  for (const std::string& item : split_comma_list(text)) {
    const bool digits = !item.empty() && item.size() <= 6 && item.find_first_not_of("0123456789") == std::string::npos;
    const int k = digits ? std::stoi(item) : -1;
    if (k < 0 || k >= cars) {
      return Status::invalid_argument("--egos: '" + item + "' is not a vehicle of this run (0.." + std::to_string(cars - 1) + ")");
    }
    if (std::find(egos.begin(), egos.end(), static_cast<uint32_t>(k)) != egos.end()) {
      return Status::invalid_argument("--egos: vehicle " + item + " is named twice (two egos with one id)");
    }
    egos.push_back(static_cast<uint32_t>(k));
  }
  if (egos.empty()) return Status::invalid_argument("--egos: no vehicle given (all, none or ids like 0,2)");
  return egos;
}

}  // namespace actformer::launcher
