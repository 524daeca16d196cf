#pragma once
// The run's child processes by name (world, ego, agent_K): started with
// their logs in the run folder, watched, faulted on purpose and stopped.
// A child that the fault schedule killed is excused from the health check
// until it is restarted; a restart appends to the same log.

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/core/status.h"
#include "common/process/child_process.h"
#include "sim_harness/launcher/fault_schedule.h"

namespace actformer::launcher {

class ChildSet {
 public:
  // The world waits this long for a FrameDone in lockstep; its grace to
  // follow the other children covers it.
  static constexpr int kLockstepTimeoutS = 10;
  static constexpr int kWorldGraceS = kLockstepTimeoutS + 5;

  explicit ChildSet(std::string out_dir) : out_dir_(std::move(out_dir)) {}
  ChildSet(const ChildSet&) = delete;
  ChildSet& operator=(const ChildSet&) = delete;
  ~ChildSet() { stop_all(); }

  // Starts `args` (argv[0] the executable) as `name`, logging to <out_dir>/<name>.log.
  Status start(const std::string& name, std::vector<std::string> args);
  // Applies one scheduled fault; an error for an unknown target. `pid` gets
  // the target's process id after the action.
  Status apply(const ProcessFault& fault, int* pid = nullptr);
  // The exit code of `name`'s current process, nullopt while it runs.
  std::optional<int> exit_code(const std::string& name);
  // Why the run failed, or "" while it is healthy. A child that exits
  // non-zero (and was not killed on purpose) is named. Children that end
  // cleanly before the world are fine if the world follows within its grace.
  std::string check(bool world_done, bool all_frames_done);
  // SIGCONT and SIGTERM to all, then SIGKILL after 5 s.
  void stop_all();
  // CPU seconds by child, over all its processes (restarts too) that were reaped.
  std::map<std::string, double> cpu_seconds() const;

 private:
  struct Child {
    std::string name;
    std::vector<std::string> args;
    process::ChildProcess process;
    bool faulted = false;
  };
  Child* find(const std::string& name);

  std::string out_dir_;
  std::vector<Child> children_;
  std::map<std::string, double> retired_cpu_s_;  // of processes a restart replaced
  std::optional<std::chrono::steady_clock::time_point> early_exit_;
};

}  // namespace actformer::launcher
