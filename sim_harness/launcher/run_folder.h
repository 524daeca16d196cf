#pragma once
// The layout of a launcher's output folder, in one place:
//   <out>/<cars>cars_<mode>/   one run (summary.json, records.pb, logs, png/)
//   <out>/eps_<eps>/           one point of an eps sweep
//   <out>/runs.json            the index: every run's cars, mode, eps and folder
// Tools and scripts find a run through runs.json (or run_folder_name), never
// by building the name themselves.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "actformer/config/record.pb.h"
#include "common/core/status.h"

namespace actformer::launcher {

struct RunFolder {
  int cars = 0;
  config::RunMode mode = config::MODE_ACTIVE;
  std::optional<double> eps;  // set for eps-sweep points
};

// "5cars_active", or "eps_0.05" for an eps-sweep point.
std::string run_folder_name(const RunFolder& run);
// The inverse of run_folder_name for "<cars>cars_<mode>"; nullopt otherwise.
std::optional<RunFolder> parse_run_folder_name(const std::string& name);

// Appends `run` to <out>/runs.json (created if missing), written whole.
Status add_to_run_index(const std::string& out, const RunFolder& run);
// The runs <out>/runs.json lists, in order.
Result<std::vector<RunFolder>> read_run_index(const std::string& out);

}  // namespace actformer::launcher
