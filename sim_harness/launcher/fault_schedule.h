#pragma once
// The launcher's process faults: what to do to which child, and when.
// Text form, events separated by ';':
//   "kill agent_2@frame=10; restart agent_2@frame=20; stop agent_3@t=4; cont agent_3@t=9"
// Actions: kill (SIGKILL), term (SIGTERM), stop (SIGSTOP), cont (SIGCONT),
// restart (SIGKILL if running, then the same command again), partition and
// heal (cut the child off the network and back: the launcher gives it a
// transport fault injector that SIGUSR1 / SIGUSR2 toggle). Targets: world,
// ego or agent_K. Triggers: frame=N (once N frames are done) or t=S
// (S seconds after the children started).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/core/status.h"

namespace actformer::launcher {

struct ProcessFault {
  enum class Action { kKill, kTerm, kStop, kCont, kRestart, kPartition, kHeal };
  enum class Trigger { kFrame, kSeconds };
  Action action = Action::kKill;
  std::string target;
  Trigger trigger = Trigger::kFrame;
  double at = 0;

  // True for partition and heal, which need the target's fault transport.
  bool cuts_network() const { return action == Action::kPartition || action == Action::kHeal; }
  // True once the trigger has passed.
  bool due(uint64_t frames_done, double elapsed_s) const;
  nlohmann::json to_json() const;
};

const char* action_name(ProcessFault::Action action);

// The schedule in the order given (events due together fire in that
// order), or an error naming the bad event.
Result<std::vector<ProcessFault>> parse_fault_schedule(const std::string& text);

}  // namespace actformer::launcher
