// actformer_launch: the main job. Runs the world, the ego and N - 1 agents on
// localhost for each mode, shows progress, and prints AP and bytes per frame
// against the baselines. With no arguments: the default intersection, 5 cars,
// the four modes, 20 lockstep frames each. The flags and the plan they make
// are launch_plan.h; running it, plan_runner.h.
//
//   actformer_launch
//   actformer_launch --modes active,all_hit --cars 3 --frames 50 --out runs/x
//   actformer_launch --sweep-cars 1,2,3,4,5 --out runs/sweep   (CSV + Markdown tables)
//   actformer_launch --modes active --faults drop=0.1,delay_ms=20 --fault-schedule "restart agent_2@frame=8"
//   actformer_launch --modes active --only agent_auto   (one host of a compose scenario; see docker/)
//   actformer_launch --modes active --attach            (that scenario's conductor)
//   actformer_launch --report runs/x                    (the tables of the runs in a folder)
//   actformer_launch --dataset data/v2x-sim --format v2x-sim --backbone net   (replay a recorded scene)
//
// The run's settings also come from ACTFORMER_SCENARIO, ACTFORMER_MODES,
// ACTFORMER_CARS, ACTFORMER_FRAMES, ACTFORMER_IMAGE_SIZE, ACTFORMER_OUT and
// ACTFORMER_FAULT_SCHEDULE, so every host of a compose scenario agrees.

#include <atomic>
#include <csignal>
#include <filesystem>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "sim_harness/launcher/attached_run.h"
#include "sim_harness/launcher/plan_runner.h"
#include "sim_harness/launcher/sweep_report.h"
#include "sim_harness/replay/scenario_loader.h"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

int fail(const std::string& message, int code) {
  spdlog::error("{}", message);
  return code;
}

int print_report(const std::string& dir) {
  auto runs = actformer::launcher::read_run_summaries(dir);
  if (!runs.is_ok()) return fail("--report: " + runs.status().message(), 2);
  if (runs->empty()) return fail("--report: no run summaries under " + dir, 2);
  actformer::launcher::write_reports(dir, *runs);
  std::printf("%s", actformer::launcher::summary_table(*runs).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace actformer;
  CLI::App app{"Run ActFormer-DDS end to end on localhost and compare the modes"};
  launcher::LaunchFlags flags;
  launcher::add_launch_flags(app, flags);
  CLI11_PARSE(app, argc, argv);
  if (!flags.report.empty()) return print_report(flags.report);
  auto plan = launcher::plan_launch(flags, replay::scenario_loader(flags.dataset));
  if (!plan.is_ok()) return fail(plan.status().message(), 2);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!flags.only.empty() || flags.attach) {
    launcher::RunSpec spec = plan->runs.front().spec;
    spec.observer = launcher::kConductor;
    if (!flags.only.empty()) return fail("--only " + flags.only + ": " + launcher::exec_child(spec, flags.only).message(), 2);
    auto summary = launcher::observe(spec, g_stop);
    if (g_stop) return 130;
    if (!summary.is_ok()) return fail(summary.status().message(), 1);
    if (Status s = launcher::add_to_run_index(plan->out, plan->runs.front().folder); !s.is_ok()) return fail(s.message(), 1);
    std::printf("%s", launcher::summary_table({*summary}).c_str());
    return 0;
  }
  auto outcome = launcher::run_plan(*plan, g_stop);
  if (!outcome.is_ok()) return fail(outcome.status().message(), 1);
  if (outcome->stopped) return 130;
  std::printf("%s", launcher::summary_table(outcome->summaries).c_str());
  std::printf("run folder: %s (summary.json, per-run records, logs and PNGs)\n", std::filesystem::absolute(plan->out).c_str());
  return 0;
}
