#include "sim_harness/launcher/plan_runner.h"

#include "common/config/vocabulary.h"
#include "sim_harness/launcher/sweep_report.h"

namespace actformer::launcher {
namespace {

// Runs `runs`, appending their summaries; false if stopped, an error if one failed.
Result<bool> run_all(const LaunchPlan& plan, const std::vector<PlannedRun>& runs, const std::atomic<bool>& stop,
                     std::vector<nlohmann::json>& summaries) {
  for (const PlannedRun& r : runs) {
    auto summary = run(r.spec, stop);
    if (stop) return false;
    if (!summary.is_ok()) {
      return Status(summary.status().code(), std::string(config::name_of(r.folder.mode)) + " with " +
                                                 std::to_string(r.folder.cars) + " cars" +
                                                 (r.folder.eps ? ", eps " + std::to_string(*r.folder.eps) : "") + ": " +
                                                 summary.status().message());
    }
    (*summary)["scenario"] = r.spec.scenario.name();
    if (r.folder.eps) (*summary)["eps"] = *r.folder.eps;
    if (Status s = add_to_run_index(plan.out, r.folder); !s.is_ok()) return s;
    summaries.push_back(std::move(summary).value());
  }
  return true;
}

}  // namespace

Result<PlanOutcome> run_plan(const LaunchPlan& plan, const std::atomic<bool>& stop) {
  PlanOutcome outcome;
  std::vector<nlohmann::json> eps_runs;
  for (auto [runs, into] : {std::pair{&plan.runs, &outcome.summaries}, std::pair{&plan.eps_runs, &eps_runs}}) {
    auto finished = run_all(plan, *runs, stop, *into);
    if (!finished.is_ok()) return finished.status();
    if (!*finished) {
      outcome.stopped = true;
      return outcome;
    }
  }
  if (!eps_runs.empty()) write_eps_sweep(plan.out, eps_runs);
  write_reports(plan.out, outcome.summaries);
  return outcome;
}

}  // namespace actformer::launcher
