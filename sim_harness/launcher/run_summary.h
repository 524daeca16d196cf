#pragma once
// The summary of one run from the ego's records and final stats:
// mode, n_cars, frames, frames_complete (every partner answered or had
// nothing to be asked), ap50, ap70 (vehicles, all ground truth in range)
// and their visible-only variants, n_ori/n_act per frame, bytes_per_frame
// (pose, request, response, total: payload plus RTPS overhead estimate, as
// the ego's bandwidth meter counted them), latency_ms (p50, p99 of the
// frame latency), the partner outcomes and stages_ms (stage_breakdown.h).

#include <vector>

#include <nlohmann/json.hpp>

#include "actformer/config/record.pb.h"

namespace actformer::launcher {

nlohmann::json summarize(const std::vector<config::FrameRecord>& records, const nlohmann::json& ego_stats, int planned_frames);

// The value at quantile q in [0, 1] (nearest rank); 0 for no values.
double quantile(std::vector<double> values, double q);

}  // namespace actformer::launcher
