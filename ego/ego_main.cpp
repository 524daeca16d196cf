// actformer_ego: the ego vehicle. The wiring: the simulator (a WorldFeed
// and simulated sensors) feeds an EgoNode, which selects, requests, fuses,
// detects and publishes; a Grader (ground truth, AP) and a FrameRecorder
// (records, pictures) observe each finished frame, and with --mcap or
// --foxglove-ws a RunRecorder (recording/run) turns it into channels. The flags and what they
// resolve to are ego_flags.h; the run loop and the stats are ego_run.h.
//
//   actformer_ego --mode active --records run/records.pb --pictures run/png

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "common/config/vocabulary.h"
#include "common/core/whole_file.h"
#include "common/pubsub/dds/dds_node.h"
#include "common/pubsub/messages.h"
#include "ego/ego_flags.h"
#include "ego/ego_run.h"
#include "ego/frame_recorder.h"
#include "recording/run/recording_flags.h"
#include "sim_harness/grading/grader.h"
#include "sim_harness/sensors/simulated_vehicle.h"

namespace {

// Errors at startup: logged, exit status 2.
int refuse(const actformer::Status& status) {
  spdlog::error("{}", status.message());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace actformer;
  CLI::App app{"ActFormer-DDS ego"};
  ego::EgoFlags flags;
  sim::VehicleFlags vehicle_flags;
  ego::RecorderOptions recorder_options;
  std::string stats_path;
  double idle_exit_s = 0;
  pubsub::TransportOptions transport;
  recording::RecordingFlags recording_flags;
  sim::add_vehicle_flags(app, vehicle_flags, /*with_model=*/false);
  ego::add_ego_flags(app, flags);
  app.add_option("--records", recorder_options.record_path, "length-delimited FrameRecord file");
  app.add_option("--pictures", recorder_options.picture_dir, "folder for PNGs");
  app.add_option("--picture-every", recorder_options.picture_every, "frames between pictures");
  app.add_option("--stats", stats_path, "write final counters and AP as JSON here");
  app.add_option("--idle-exit", idle_exit_s, "exit after this many seconds without a frame (0: never)");
  recording::add_recording_flags(app, recording_flags);
  transport.add_to(app);
  CLI11_PARSE(app, argc, argv);

  auto backbone = config::parse_backbone_kind(vehicle_flags.backbone);
  if (!backbone.is_ok()) return refuse(backbone.status());
  auto options = ego::resolve_ego_options(flags, *backbone);
  if (!options.is_ok()) return refuse(options.status());
  auto vehicle = sim::simulated_vehicle(vehicle_flags, options->ego_id, &options->model);
  if (!vehicle.is_ok()) return refuse(vehicle.status());
  options->grid = config::bev_grid_of(vehicle->scenario);
  options->partners = config::partners_of(vehicle->scenario, options->ego_id);
  auto dds = pubsub::open_dds_node(pubsub::ego_node_name(options->ego_id), transport);
  if (!dds.is_ok()) return refuse(dds.status());
  auto recorder = ego::FrameRecorder::create(recorder_options);
  if (!recorder.is_ok()) return refuse(recorder.status());
  auto grader = std::make_shared<grading::Grader>(vehicle->scenario, options->ego_id, vehicle->history);
  options->observers = {grader, std::shared_ptr<ego::FrameObserver>(std::move(recorder).value())};
  std::unique_ptr<recording::RunRecording> recording;
  if (recording_flags.enabled()) {
    auto opened = recording::RunRecording::open(recording_flags, options->ego_id);
    if (!opened.is_ok()) return refuse(opened.status());
    recording = std::move(opened).value();
    vehicle->sensors->keep_images(recording->wants_images());
    options->observers.push_back(recording->observer());
  }
  auto worker = std::make_shared<Worker>();  // every event and tick: the node is single-threaded
  options->dispatch = [worker](std::function<void()> f) { worker->post(std::move(f)); };
  auto node = ego::EgoNode::create(*dds->bus, *options, vehicle->sensors);
  if (!node.is_ok()) return refuse(node.status());
  ego::EgoNode* ego = node->get();
  auto wiring = sim::wire_world_feed(
      *dds->bus, *vehicle, options->ego_id, [worker, ego](const vehicle::FrameTick& tick) { worker->post([ego, tick] { ego->on_frame(tick); }); },
      [ego](pubsub::FramePathReport& report) { ego->declare_paths(report); });
  if (!wiring.is_ok()) return refuse(wiring.status());
  pubsub::install_stop_handlers();
  spdlog::info("ego up: mode {}, scenario '{}'", flags.mode, vehicle->scenario.name());
  ego::run_until_done(*ego, *worker, {idle_exit_s, pubsub::stop_requested});

  nlohmann::json stats = ego::ego_stats(*ego);
  stats.update(grading::grader_stats(*grader));
  stats.update({{"mode", flags.mode},
                {"bad_world_states", wiring->feed->rejected()},
                {"callback_exceptions", dds->bus->callback_exceptions()},
                {"malformed_samples", pubsub::malformed_samples_total()},
                {"corrupt_samples", pubsub::corrupt_samples_total()}});
  if (recording) {
    if (Status s = recording->finish(); !s.is_ok()) spdlog::error("ego: recording: {}", s.message());
    stats["recording"] = recording->stats();
  }
  spdlog::info("ego done: {}", stats.dump());
  // Written whole: a conductor on another host takes the file's existence as "the ego is done".
  if (!stats_path.empty()) {
    if (Status s = write_whole_file(stats_path, stats.dump(2) + "\n"); !s.is_ok()) spdlog::error("ego: {}", s.message());
  }
  dds->write_traffic();
  return 0;
}
