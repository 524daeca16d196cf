#include "sim_harness/launcher/fault_runner.h"

#include <chrono>
#include <set>

#include <spdlog/spdlog.h>

namespace actformer::launcher {

FaultRunner::FaultRunner(const std::vector<ProcessFault>& schedule, const std::string& out_dir)
    : pending_(schedule), log_(out_dir + "/fault_events.jsonl") {
  nlohmann::json planned = nlohmann::json::array();
  for (const ProcessFault& f : schedule) planned.push_back(f.to_json());
  if (!schedule.empty()) std::ofstream(out_dir + "/fault_schedule.json") << planned.dump(2) << "\n";
}

std::string FaultRunner::fire_due(const Apply& apply, uint64_t frames_done, double elapsed_s) {
  std::set<std::string> acted_on;
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (!it->due(frames_done, elapsed_s) || !acted_on.insert(it->target).second) {
      ++it;
      continue;
    }
    int pid = -1;
    if (Status s = apply(*it, &pid); !s.is_ok()) return s.message();
    nlohmann::json event = it->to_json();
    event["frames_done"] = frames_done;
    event["elapsed_s"] = elapsed_s;
    event["wall_time_ns"] =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
    event["pid"] = pid;
    spdlog::info("launcher: fault {} {} at {:.2f} s, frame {}", action_name(it->action), it->target, elapsed_s, frames_done);
    log_ << event.dump() << std::endl;
    events_.push_back(event);
    it = pending_.erase(it);
  }
  return "";
}

}  // namespace actformer::launcher
