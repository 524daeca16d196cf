#pragma once
// Runs a launch plan (launch_plan.h): every run in order, each added to the
// run index (runs.json) once its summary is written, then the tables of the
// sweep (tables.md, sweep.csv, eps_sweep.csv). Stops at the first run that
// fails, or as soon as `stop` is set.

#include <atomic>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim_harness/launcher/launch_plan.h"

namespace actformer::launcher {

struct PlanOutcome {
  bool stopped = false;                 // `stop` was set: what ran is kept
  std::vector<nlohmann::json> summaries;  // of the mode x cars runs, in order
};

Result<PlanOutcome> run_plan(const LaunchPlan& plan, const std::atomic<bool>& stop);

}  // namespace actformer::launcher
