// bench_faults: one table row per fault, each a real run of the world, the
// ego and the agents over Fast DDS (UDP), against the fault-free run of the
// same scenario and seed measured in the same invocation.
//
//   bench_faults --out runs/faults                 (all sections)
//   bench_faults --sections basic --cars 5 --frames 20
//
// Sections: basic (process and transport faults, active mode), noise (pose
// noise per mode), delay (answer delay per mode, at 10 Hz so that 100 ms is
// one frame). Writes faults.md and faults.json into --out.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "common/config/record_io.h"
#include "common/config/vocabulary.h"
#include "sim_harness/launcher/fault_report.h"
#include "sim_harness/launcher/launcher.h"
#include "sim_harness/scenarios/builtin_scenarios.h"

namespace {
using namespace actformer;
using nlohmann::json;

std::atomic<bool> g_stop{false};

struct Measured {
  json summary;
  std::vector<config::FrameRecord> records;
};

class Bench {
 public:
  Bench(launcher::RunSpec base, std::string out) : base_(std::move(base)), out_(std::move(out)) {}

  // Runs `spec` into <out>/<name>; exits the process on failure (a bench must not report half a table).
  Measured run(const std::string& name, launcher::RunSpec spec) {
    spec.out_dir = out_ + "/" + name;
    std::fprintf(stderr, "== %s\n", name.c_str());
    auto summary = launcher::run(spec, g_stop);
    if (!summary.is_ok()) {
      spdlog::error("{}: {}", name, summary.status().message());
      std::exit(1);
    }
    auto records = config::read_records(spec.out_dir + "/records.pb");
    return {*summary, records.is_ok() ? *records : std::vector<config::FrameRecord>{}};
  }
  launcher::RunSpec spec(config::RunMode mode) const {
    launcher::RunSpec s = base_;
    s.mode = mode;
    return s;
  }

 private:
  launcher::RunSpec base_;
  std::string out_;
};

std::string outcomes_text(const json& summary) {
  std::ostringstream text;
  for (const auto& [reason, count] : summary["partner_outcomes"].items()) {
    text << (text.tellp() > 0 ? " " : "") << reason << ":" << count.get<int>();
  }
  return text.str();
}

std::string fmt_ap(const json& s, const json& reference, const char* key) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3f (%+.1f)", s[key].get<double>(), 100 * (s[key].get<double>() - reference[key].get<double>()));
  return buffer;
}

// The slowest frame (ms, ego latency) finished after the run's first process
// fault, or over the whole run when it has none.
double worst_frame_ms(const Measured& m) {
  int64_t since = 0;
  const json events = m.summary.value("process_faults", json::array());
  if (!events.empty()) since = events[0].value("wall_time_ns", int64_t{0});
  double worst = 0;
  for (const config::FrameRecord& r : m.records) {
    if (r.wall_time_ns() > since) worst = std::max(worst, r.latency().total_ms());
  }
  return worst;
}

struct BasicRow {
  std::string name, faults, schedule, note;
  int cars_less = 0;
  uint32_t watch_agent = 0;  // outage reported for this agent (0: none)
  std::string child_arg = "";  // NAME=ARG for one child
  double skew_ms = 0;          // agent_2's clock offset the ego should estimate (0: none)
};

// The worst |estimated - true| clock offset of agent 2 from frame 10 on, in
// ms ("—" when no frame from 10 on has an estimate of it).
std::string estimate_error(const Measured& m, double skew_ms) {
  double worst = -1;
  for (const config::FrameRecord& r : m.records) {
    if (r.frame_id() < 10) continue;
    for (const config::PartnerOutcome& p : r.partners()) {
      if (p.agent_id() == 2 && p.has_clock_offset_ms()) worst = std::max(worst, std::abs(p.clock_offset_ms() - skew_ms));
    }
  }
  if (worst < 0) return "—";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", worst);
  return buffer;
}

void basic_section(Bench& bench, int cars, std::ostream& md, json& out) {
  const Measured clean = bench.run("fault_free", bench.spec(config::MODE_ACTIVE));
  const std::vector<BasicRow> rows = {
      {"fault-free", "", "", ""},
      {"one car fewer (reference)", "", "", "", 1},
      {"partner killed (agent_2 at frame 5)", "", "kill agent_2@frame=5", "", 0, 2},
      {"partner restarted (agent_2 at frame 5)", "", "restart agent_2@frame=5", "", 0, 2},
      {"partner frozen (SIGSTOP agent_2 frames 5-8)", "", "stop agent_2@frame=5; cont agent_2@frame=8", "", 0, 2},
      {"5% drop, every link", "drop=0.05,seed=7", "", ""},
      {"10% drop + 20 ms delay, every link", "drop=0.1,delay_ms=20,seed=7", "", ""},
      {"1% of datagrams: a payload byte corrupted", "corrupt=0.01,seed=7", "", ""},
      {"3% of datagrams: a payload byte corrupted", "corrupt=0.03,seed=7", "", ""},
      {"0.1% of datagrams: any byte corrupted", "corrupt_any=0.001,seed=7", "", ""},
      {"partition of agent_2 (frames 5-10)", "", "partition agent_2@frame=5; heal agent_2@frame=10", "", 0, 2},
      {"world server restarted (frame 8)", "", "restart world@frame=8", ""},
      {"agent_2 clock 100 ms ahead", "", "", "", 0, 0, "agent_2=--clock-skew-ms=100", 100},
      {"agent_2 clock 500 ms ahead (raw stamps past the 250 ms age gate; estimated)", "", "", "", 0, 0, "agent_2=--clock-skew-ms=500", 500},
      {"agent_2 clock 2000 ms ahead (estimated)", "", "", "", 0, 0, "agent_2=--clock-skew-ms=2000", 2000},
  };
  md << "| fault | frames complete | partner outcomes | recovery s | longest outage s | worst frame ms (after the fault) | "
        "AP@0.5 (pts vs fault-free) | AP@0.7 | bytes/frame | detections identical to fault-free | "
        "agent_2 clock estimate error ms (frames 10+) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const BasicRow& row : rows) {
    launcher::RunSpec spec = bench.spec(config::MODE_ACTIVE);
    if (row.cars_less > 0) spec.scenario = launcher::with_cars(spec.scenario, cars - row.cars_less);
    if (!row.faults.empty()) spec.transport.faults = *pubsub::FaultSpec::parse(row.faults);
    if (!row.schedule.empty()) spec.process_faults = *launcher::parse_fault_schedule(row.schedule);
    if (const std::size_t eq = row.child_arg.find('='); eq != std::string::npos) {
      spec.child_args[row.child_arg.substr(0, eq)].push_back(row.child_arg.substr(eq + 1));
    }
    const Measured m = row.name == "fault-free" ? clean : bench.run("basic_" + std::to_string(&row - rows.data()), spec);
    std::string recovery;
    for (const launcher::Recovery& r : launcher::recoveries(m.summary.value("process_faults", json::array()), m.records)) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%s%s %s %.2f", recovery.empty() ? "" : "; ", r.action.c_str(), r.target.c_str(), r.seconds);
      recovery += r.seconds < 0 ? std::string(recovery.empty() ? "" : "; ") + r.action + " " + r.target + " never" : buffer;
    }
    const double outage = row.watch_agent ? launcher::longest_outage_s(m.records, row.watch_agent) : 0;
    launcher::DetectionAgreement same = launcher::compare_detections(m.records, clean.records);
    if (row.cars_less > 0) same = {};  // another scene: nothing to compare
    char line[512];
    std::snprintf(line, sizeof line, "| %s | %d/%d | %s | %s | %s | %.0f | %s | %s | %.2f MB | %d/%d | %s |\n", row.name.c_str(),
                  m.summary["frames_complete"].get<int>(), m.summary["frames_recorded"].get<int>(), outcomes_text(m.summary).c_str(),
                  recovery.empty() ? "—" : recovery.c_str(), row.watch_agent ? std::to_string(outage).substr(0, 4).c_str() : "—",
                  worst_frame_ms(m),
                  fmt_ap(m.summary, clean.summary, "ap50").c_str(), fmt_ap(m.summary, clean.summary, "ap70").c_str(),
                  m.summary["bytes_per_frame"]["total"].get<double>() / 1e6, same.identical, same.compared,
                  row.skew_ms > 0 ? estimate_error(m, row.skew_ms).c_str() : "—");
    md << line << std::flush;
    std::fputs(line, stdout);
    out["basic"].push_back({{"fault", row.name}, {"summary", m.summary}, {"outage_s", outage}, {"identical", same.identical},
                            {"compared", same.compared}});
  }
}

// AP per mode for each level of one application fault; single once (no partner is asked).
void level_section(Bench& bench, const std::string& title, const std::vector<std::pair<std::string, std::vector<std::string>>>& levels,
                   launcher::RunSpec (*adjust)(launcher::RunSpec), std::ostream& md, json& out) {
  const Measured single = bench.run(title + "_single", adjust(bench.spec(config::MODE_SINGLE)));
  md << "\n| " << title << " | single AP@0.5 / AP@0.7 | all_hit AP@0.5 / AP@0.7 | active AP@0.5 / AP@0.7 |\n|---|---|---|---|\n";
  for (const auto& [level, args] : levels) {
    std::map<std::string, json> by_mode;
    for (const char* mode : {"all_hit", "active"}) {
      launcher::RunSpec spec = adjust(bench.spec(*config::parse_run_mode(mode)));
      spec.agent_args = args;
      by_mode[mode] = bench.run(title + "_" + level + "_" + mode, spec).summary;
    }
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f |\n", level.c_str(), single.summary["ap50"].get<double>(),
                  single.summary["ap70"].get<double>(), by_mode["all_hit"]["ap50"].get<double>(), by_mode["all_hit"]["ap70"].get<double>(),
                  by_mode["active"]["ap50"].get<double>(), by_mode["active"]["ap70"].get<double>());
    md << line << std::flush;
    std::fputs(line, stdout);
    out[title].push_back({{"level", level}, {"single", single.summary}, {"all_hit", by_mode["all_hit"]}, {"active", by_mode["active"]}});
  }
}

launcher::RunSpec as_is(launcher::RunSpec spec) { return spec; }
launcher::RunSpec at_10hz(launcher::RunSpec spec) {
  spec.scenario.set_rate_hz(10);
  return spec;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fault-injection table: one real run per fault"};
  std::string out = "runs/faults", sections = "basic,noise,delay", scenario_name = sim::kDefaultScenario;
  int cars = 5, frames = 20;
  app.add_option("--out", out, "folder for the runs, faults.md and faults.json");
  app.add_option("--sections", sections, "comma-separated: basic, noise, delay");
  app.add_option("--scenario", scenario_name, "built-in name or .pbtxt path");
  app.add_option("--cars", cars, "connected vehicles, ego included")->check(CLI::Range(2, 20));
  app.add_option("--frames", frames, "lockstep frames per run")->check(CLI::Range(10, 10000));
  CLI11_PARSE(app, argc, argv);
  auto scenario = sim::load_scenario(scenario_name);
  if (!scenario.is_ok()) {
    spdlog::error("{}", scenario.status().message());
    return 2;
  }
  scenario->set_frames(frames);
  launcher::RunSpec base;
  base.scenario = launcher::with_cars(*scenario, cars);
  base.transport.kind = pubsub::TransportConfig::Kind::kUdp;
  base.transport.domain_id = 50 + static_cast<uint32_t>(getpid() % 150);
  base.bin_dir = launcher::default_bin_dir();
  base.picture_every = 0;
  Bench bench(base, out);
  std::filesystem::create_directories(out);
  std::ofstream md(out + "/faults.md");
  json results;
  std::printf("%d cars, %d lockstep frames per run, UDP, pose and frame deadlines 2000 ms each\n", cars, frames);
  md << cars << " cars, " << frames << " lockstep frames per run, UDP, pose and frame deadlines 2000 ms each (`bench_faults`)\n\n";
  if (sections.find("basic") != std::string::npos) basic_section(bench, cars, md, results);
  if (sections.find("noise") != std::string::npos) {
    level_section(bench, "pose noise (m / deg)",
                  {{"0 / 0", {}},
                   {"0.2 / 0.2", {"--pose-noise-m=0.2", "--pose-noise-deg=0.2"}},
                   {"0.4 / 0.4", {"--pose-noise-m=0.4", "--pose-noise-deg=0.4"}},
                   {"0.6 / 0.6", {"--pose-noise-m=0.6", "--pose-noise-deg=0.6"}}},
                  as_is, md, results);
  }
  if (sections.find("delay") != std::string::npos) {
    level_section(bench, "answer delay at 10 Hz (ms)",
                  {{"0", {}}, {"100", {"--answer-delay-frames=1"}}, {"200", {"--answer-delay-frames=2"}}, {"400", {"--answer-delay-frames=4"}}},
                  at_10hz, md, results);
  }
  std::ofstream(out + "/faults.json") << results.dump(2) << "\n";
  std::printf("tables: %s/faults.md\n", out.c_str());
  return 0;
}
