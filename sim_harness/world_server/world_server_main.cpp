// actformer_world: owns the clock. Publishes WorldState (the simulated
// world's, or with --dataset a recorded scene's: world_frames.h) at the
// rate, or in lockstep (a frame advances only when every ego of --egos
// reports it done on FrameDone, or at the lockstep timeout, which names the
// egos that were late). Frame 0 waits at the StartGate until every
// expected node's frame paths are matched. Exits after the last frame or on
// SIGINT/SIGTERM. The frames are world_loop.h; FrameDones, done_tracker.h;
// resuming a run after a restart (--progress), world_progress.h.

#include <optional>
#include <random>

#include <CLI/CLI.hpp>
#include <spdlog/fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "common/pubsub/dds/dds_node.h"
#include "common/pubsub/messages.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/world_server/world_frames.h"
#include "sim_harness/world_server/world_progress.h"

int main(int argc, char** argv) {
  using namespace actformer;
  CLI::App app{"Simulated world server: publishes WorldState frames"};
  sim::WorldFrameFlags source{sim::kDefaultScenario};
  double start_timeout = 30;
  std::optional<uint64_t> start_frame;
  sim::WorldLoopOptions loop;
  std::vector<std::string> wait_for;
  std::vector<uint32_t> egos;
  pubsub::TransportOptions transport;
  app.add_option("--scenario", source.scenario, "built-in name or .pbtxt path");
  replay::add_dataset_flags(app, source.dataset);
  app.add_option("--frames", source.frames, "override the scenario's frame count (a dataset's: at most its scene's)")->check(CLI::NonNegativeNumber);
  app.add_option("--rate", source.rate_hz, "override the scenario's (the dataset's) rate (Hz)")->check(CLI::NonNegativeNumber);
  app.add_flag("--lockstep", loop.lockstep, "advance only when every ego reports each frame done");
  app.add_option("--egos", egos, "the ego ids a lockstep frame waits for (default: the ego_K of --wait-for, else 0)")
      ->delimiter(',')
      ->check(CLI::Range(0, 1 << 20));
  app.add_option("--lockstep-timeout", loop.lockstep_timeout_s, "seconds to wait for FrameDone before moving on");
  app.add_option("--wait-for", wait_for,
                 "nodes (e.g. ego_0 agent_1) whose frame paths must all be matched before frame 0: their WorldState readers, "
                 "and for egos and agents every path their NodeReady reports (lockstep default: the egos of --egos)")
      ->delimiter(',');
  app.add_option("--progress", loop.progress_path, "write the run's progress here after every frame, and resume the run it holds if it exists");
  app.add_option("--start-frame", start_frame, "the first frame to publish (default 0, or the --progress file's next frame)");
  app.add_option("--start-timeout", start_timeout, "seconds to wait for those paths; then frame 0 goes anyway, and the log names what was missing");
  transport.add_to(app);
  CLI11_PARSE(app, argc, argv);

  auto frames = sim::world_frames(source);
  auto dds = frames.is_ok() ? pubsub::open_dds_node(pubsub::kWorldNodeName, transport) : frames.status();
  if (!dds.is_ok()) {
    spdlog::error("{}", dds.status().message());
    return 2;
  }
  auto publisher = dds->bus->publisher(pubsub::topics::kWorldState);
  auto start = sim::world_start(loop.progress_path, start_frame, std::random_device{}() * 0x100000000ull + std::random_device{}());
  if (!start.is_ok()) {
    spdlog::error("{}", start.status().message());
    return 2;
  }
  loop.run_id = start->run_id;
  loop.start_frame = start->next_frame;
  if (loop.start_frame > 0) spdlog::info("run {:016x} resumes at frame {}", loop.run_id, loop.start_frame);
  loop.stop = pubsub::stop_requested;
  sim::resolve_waits(egos, wait_for, loop.lockstep);
  sim::DoneTracker done(loop.run_id, egos);
  auto done_sub = dds->bus->subscribe(pubsub::topics::kFrameDone, [&](const msg::FrameDone& d, const pubsub::SampleInfo&) {
    done.report(d.ego_id(), d.frame_id(), d.run_id());
  });
  sim::StartGate gate(wait_for);
  auto ready_sub = dds->bus->subscribe(pubsub::topics::kNodeReady, [&gate](const msg::NodeReady& r, const pubsub::SampleInfo& info) {
    if (Status s = gate.accept(r, info.source); !s.is_ok() && gate.refused() <= 10) spdlog::warn("{}", s.message());
  });
  if (done_sub.is_ok()) done.watch_presence([&done_sub] { return done_sub->matched_writer_nodes(); });
  for (const Status* s : {&publisher.status(), &done_sub.status(), &ready_sub.status()}) {
    if (!s->is_ok()) {
      spdlog::error("{}", s->message());
      return 2;
    }
  }
  pubsub::install_stop_handlers();
  sim::wait_at_gate(gate, [&] {
    return sim::WorldEnds{{pubsub::topics::kWorldState.name, publisher->matched_reader_nodes()},
                          {pubsub::topics::kFrameDone.name, done_sub->matched_writer_nodes()}};
  }, start_timeout, pubsub::stop_requested);
  // Two nodes with one id at the start: the run does not start, and the log
  // names it. (Later, a restarted node and its old participant, not yet
  // dropped by DDS, look the same, so only the start is checked.)
  if (const auto twice = gate.duplicates({{pubsub::topics::kWorldState.name, publisher->matched_reader_nodes()}}); !twice.empty()) {
    spdlog::error("refusing to run: {} joined more than once (two processes with one id)", fmt::join(twice, ", "));
    return 2;
  }
  spdlog::info("{}, {}", frames->description, loop.lockstep ? "lockstep" : "real time");
  const int missed = sim::publish_frames(frames->make, frames->frames, frames->rate_hz, *publisher, done, loop);
  (void)publisher->wait_for_acknowledgments(std::chrono::seconds(2));
  spdlog::info("{} ({} lockstep timeouts, {} FrameDones of an earlier run and {} of unknown egos ignored, {} copies)",
               pubsub::stop_requested() ? "stopped" : "done", missed, done.stale(), done.unexpected(), dds->bus->duplicate_copies());
  dds->write_traffic();
  return 0;
}
