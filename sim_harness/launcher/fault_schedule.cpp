#include "sim_harness/launcher/fault_schedule.h"

#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>

namespace actformer::launcher {
namespace {

struct Named {
  const char* name;
  ProcessFault::Action action;
};
constexpr Named kActions[] = {{"kill", ProcessFault::Action::kKill},
                              {"term", ProcessFault::Action::kTerm},
                              {"stop", ProcessFault::Action::kStop},
                              {"cont", ProcessFault::Action::kCont},
                              {"restart", ProcessFault::Action::kRestart},
                              {"partition", ProcessFault::Action::kPartition},
                              {"heal", ProcessFault::Action::kHeal}};

Result<ProcessFault> parse_event(const std::string& text) {
  static const std::regex kEvent(R"(\s*([a-z]+)\s+(world|ego|(?:ego|agent|vehicle)_[0-9]+)\s*@\s*(frame|t)\s*=\s*([0-9]+(\.[0-9]+)?)\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, kEvent)) {
    return Status::invalid_argument("fault event '" + text + "' is not 'ACTION TARGET@frame=N' or 'ACTION TARGET@t=SECONDS' " +
                                    "(ACTION: kill, term, stop, cont, restart, partition, heal; TARGET: world, ego, ego_K, agent_K, vehicle_K)");
  }
  ProcessFault fault;
  const auto action = std::find_if(std::begin(kActions), std::end(kActions), [&](const Named& a) { return m[1] == a.name; });
  if (action == std::end(kActions)) return Status::invalid_argument("unknown fault action '" + m[1].str() + "' in '" + text + "'");
  fault.action = action->action;
  fault.target = m[2];
  fault.trigger = m[3] == "frame" ? ProcessFault::Trigger::kFrame : ProcessFault::Trigger::kSeconds;
  fault.at = std::stod(m[4]);
  if (fault.trigger == ProcessFault::Trigger::kFrame && fault.at != std::floor(fault.at)) {
    return Status::invalid_argument("fault event '" + text + "': frame must be a whole number");
  }
  return fault;
}

}  // namespace

const char* action_name(ProcessFault::Action action) {
  for (const Named& a : kActions) {
    if (a.action == action) return a.name;
  }
  return "?";
}

bool ProcessFault::due(uint64_t frames_done, double elapsed_s) const {
  return trigger == Trigger::kFrame ? static_cast<double>(frames_done) >= at : elapsed_s >= at;
}

nlohmann::json ProcessFault::to_json() const {
  return {{"action", action_name(action)}, {"target", target}, {trigger == Trigger::kFrame ? "frame" : "t_s", at}};
}

Result<std::vector<ProcessFault>> parse_fault_schedule(const std::string& text) {
  std::vector<ProcessFault> schedule;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ';');) {
    if (item.find_first_not_of(" \t\n") == std::string::npos) continue;
    auto fault = parse_event(item);
    if (!fault.is_ok()) return fault.status();
    schedule.push_back(*fault);
  }
  return schedule;
}

}  // namespace actformer::launcher
