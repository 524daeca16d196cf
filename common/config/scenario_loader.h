#pragma once
// Loads and validates scenarios (scenario.proto, Protobuf text format).
// Errors name the source, and the line and column of a parse error or the
// field path of an out-of-range value:
//   "town.pbtxt:3:5: Message type "actformer.config.Town" has no field named "blokcs_x"."
//   "town.pbtxt: town.blocks_x: must be in [1, 20], got 0"

#include <string>
#include <vector>

#include "actformer/config/scenario.pb.h"
#include "common/core/status.h"
#include "common/geometry/bev_grid.h"
#include "common/geometry/pinhole_camera.h"

namespace actformer::config {

// Parses `text` (named `source` in errors), fills the defaults (the six
// camera rig when none is given) and validates.
Result<Scenario> parse_scenario(const std::string& text, const std::string& source);
Result<Scenario> load_scenario_file(const std::string& path);
// Ok iff every field is in range; the message names the field.
Status validate_scenario(const Scenario& scenario, const std::string& source);

// A 64-bit digest of the scenario without its clock (frames, rate_hz), by
// deterministic serialization, carried in WorldState so peers loaded from
// another scenario are noticed.
uint64_t scenario_digest(const Scenario& scenario);

// The scenario's BEV grid and camera rig as geometry types.
geometry::BevGridSpec bev_grid_of(const Scenario& scenario);
// The connected vehicles other than `ego_id`: the partners of that ego.
std::vector<uint32_t> partners_of(const Scenario& scenario, uint32_t ego_id);
std::vector<geometry::PinholeCamera> camera_rig_of(const Scenario& scenario);
// The rig's camera names, in rig order.
std::vector<std::string> camera_names_of(const Scenario& scenario);

}  // namespace actformer::config
