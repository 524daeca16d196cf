#pragma once
// Which vehicles of a run are egos, which serve as agents, and what their
// processes and outputs are called. Vehicle K (0..cars-1) runs an ego when
// K is in the run's egos; it serves as an agent when another vehicle is an
// ego (someone asks it) and the mode asks partners at all (not single).
// A vehicle with both roles is one process, actformer_vehicle.
//
//   child name   roles          nodes on the wire
//   ego          ego 0 alone    ego_0           (the name of the one-ego runs)
//   ego_K        ego alone      ego_K
//   agent_K      agent alone    agent_K
//   vehicle_K    both           agent_K, ego_K
//
// An ego's files (records.pb, png/, ego_stats.json, run.mcap) are in the
// run folder for ego 0 and in <run>/ego_K/ for the others.

#include <cstdint>
#include <string>
#include <vector>

#include "common/config/vocabulary.h"
#include "common/core/status.h"

namespace actformer::launcher {

struct VehicleRole {
  uint32_t id = 0;
  bool ego = false;
  bool agent = false;
};

// Every vehicle with a role, by id.
std::vector<VehicleRole> vehicle_roles(int cars, const std::vector<uint32_t>& egos, config::RunMode mode);

// The processes of those vehicles: one each, or with `separate_roles` an
// ego process and an agent process for a vehicle with both roles (they
// render and run the backbone twice: the baseline actformer_vehicle saves).
std::vector<VehicleRole> process_roles(const std::vector<VehicleRole>& vehicles, bool separate_roles);

std::string child_name(const VehicleRole& vehicle);
// The participant names of its nodes: agent_K and/or ego_K.
std::vector<std::string> node_names(const VehicleRole& vehicle);
// The DDS node a child's transport faults are named by: its agent's, else its ego's.
std::string fault_node_of(const VehicleRole& vehicle);
// Where ego `ego_id`'s files go.
std::string ego_output_dir(const std::string& run_dir, uint32_t ego_id);

// --egos: "all", "none" or vehicle ids "K,..." (each in 0..cars-1, none twice);
// an error names the bad item.
Result<std::vector<uint32_t>> parse_egos(const std::string& text, int cars);

}  // namespace actformer::launcher
