#pragma once
// Where a run's time goes, from its frame records: per stage, the p50, p99
// and mean in milliseconds. Ego stages are one value per frame; partner
// stages one per answered (frame, partner), as the agent reported them,
// plus `transfer` = request -> response at the ego minus the agent's queue
// and serving (the request and response on the wire and in DDS). Stages in
// the order of a frame: stage_names().

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "actformer/config/record.pb.h"

namespace actformer::launcher {

const std::vector<std::string>& stage_names();

// {stage: {"p50", "p99", "mean", "n"}} over the records; stages with no value are left out.
nlohmann::json stage_times(const std::vector<config::FrameRecord>& records);

// Rows of stages, a column per run ("p50 / p99"), from each run's "stages_ms".
std::string stage_table(const std::vector<nlohmann::json>& runs);

// stages.csv rows for the plot script: mode,n_cars,stage,p50,p99,mean.
std::string stage_csv(const std::vector<nlohmann::json>& runs);

}  // namespace actformer::launcher
