#pragma once
// The run's summary.json from its egos' files (vehicle_roles.h says where
// each ego's are). The top-level keys are run_summary.h's, for ego 0 (or
// the first ego when vehicle 0 is not one); with them:
//   per_ego          per ego: ego_id, ap50, ap70, frames_complete,
//                    n_ori/n_act per frame, bytes_in (poses and responses
//                    received) and bytes_out (requests sent) per frame,
//                    latency_ms, partner_outcomes; an ego without records
//                    gets "error"
//   egos_mean        the mean of those numbers over the egos with records
//   egos_worst_ap50  the lowest ap50 of them
//   all_egos         bytes per frame over every link of the run (the sum
//                    of every ego's), and the stage times (stage_breakdown.h)
//                    over every ego's records, the agents' serving among them
//   agents           per agent, what each ego got from it (requests,
//                    served, dropped_late, dropped_full, waits: agent_run.h)
// `extra` (wall time, CPU seconds, faults) is merged in last.

#include <nlohmann/json.hpp>

#include "common/core/status.h"
#include "sim_harness/launcher/launcher.h"

namespace actformer::launcher {

// Writes <out_dir>/summary.json and returns it; an error if no ego left records.
Result<nlohmann::json> write_run_summary(const RunSpec& spec, const nlohmann::json& extra);

}  // namespace actformer::launcher
