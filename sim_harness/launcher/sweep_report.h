#pragma once
// Reports over several runs: a plain-text table for the terminal (with the
// stage breakdown under it), and in the run folder stages.csv, summary.json (the active run's keys at the top level, when
// there is one, plus every run under "runs"), sweep.csv, and tables.md
// shaped like the paper's Table 2 (AP@0.5 / AP@0.7 per N_car) and Table 5
// (N_ori, N_act, P = N_act / N_ori).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/core/status.h"

namespace actformer::launcher {

// The summary.json of every run folder directly under `dir` (the layout
// the launcher writes: <cars>cars_<mode>/), by car count, then mode in the
// order single, all_hit, active, feature_map; an error names a bad file.
Result<std::vector<nlohmann::json>> read_run_summaries(const std::string& dir);

std::string summary_table(const std::vector<nlohmann::json>& runs);
void write_reports(const std::string& out_dir, const std::vector<nlohmann::json>& runs);
// eps_sweep.csv: eps, AP and bytes of active-mode runs at several thresholds.
void write_eps_sweep(const std::string& out_dir, const std::vector<nlohmann::json>& runs);

}  // namespace actformer::launcher
