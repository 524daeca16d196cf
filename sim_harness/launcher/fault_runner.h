#pragma once
// Fires a run's scheduled process faults when they are due, and keeps the
// record: the schedule in <out_dir>/fault_schedule.json, each event as it
// happened (wall time, frame, pid) in fault_events.jsonl and events().
// Who applies a fault is the caller's: the launcher signals its children;
// a compose conductor asks the host to act on containers.

#include <cstdint>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/core/status.h"
#include "sim_harness/launcher/fault_schedule.h"

namespace actformer::launcher {

class FaultRunner {
 public:
  // Applies one fault; sets *pid to the target's process id after it (-1: unknown).
  using Apply = std::function<Status(const ProcessFault&, int* pid)>;

  FaultRunner(const std::vector<ProcessFault>& schedule, const std::string& out_dir);

  // The error of a fault that could not be applied, or "". One event per
  // target per call: when progress jumped past two events of one target
  // (partition, then heal), the second waits for the next call.
  std::string fire_due(const Apply& apply, uint64_t frames_done, double elapsed_s);
  const nlohmann::json& events() const { return events_; }

 private:
  std::vector<ProcessFault> pending_;
  std::ofstream log_;
  nlohmann::json events_ = nlohmann::json::array();
};

}  // namespace actformer::launcher
