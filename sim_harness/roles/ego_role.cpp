#include "sim_harness/roles/ego_role.h"

#include <spdlog/spdlog.h>

#include "common/config/scenario_loader.h"
#include "common/core/whole_file.h"
#include "common/pubsub/messages.h"
#include "ego/ego_run.h"

namespace actformer::roles {

void add_ego_role_flags(CLI::App& app, EgoRoleFlags& flags) {
  ego::add_ego_flags(app, flags.ego);
  app.add_option("--records", flags.recorder.record_path, "length-delimited FrameRecord file");
  app.add_option("--pictures", flags.recorder.picture_dir, "folder for PNGs");
  app.add_option("--picture-every", flags.recorder.picture_every, "frames between pictures");
  app.add_option("--stats", flags.stats_path, "write final counters and AP as JSON here");
  app.add_option("--idle-exit", flags.idle_exit_s, "exit after this many seconds without a frame (0: never)");
  recording::add_recording_flags(app, flags.recording);
}

EgoRole::~EgoRole() = default;

Result<std::unique_ptr<EgoRole>> EgoRole::create(const EgoRoleFlags& flags, ego::EgoOptions options, pubsub::DdsNode& dds,
                                                 const sim::SimulatedVehicle& vehicle, std::shared_ptr<vehicle::SensorSource> sensors) {
  std::unique_ptr<EgoRole> role(new EgoRole(flags, dds));
  options.grid = config::bev_grid_of(vehicle.scenario);
  options.partners = config::partners_of(vehicle.scenario, options.ego_id);
  auto recorder = ego::FrameRecorder::create(flags.recorder);
  if (!recorder.is_ok()) return recorder.status();
  role->grader_ = std::make_shared<grading::Grader>(vehicle.scenario, options.ego_id, vehicle.history);
  std::vector<std::shared_ptr<ego::FrameObserver>> observers = {role->grader_, std::shared_ptr<ego::FrameObserver>(std::move(recorder).value())};
  if (flags.recording.enabled()) {
    auto opened = recording::RunRecording::open(flags.recording, options.ego_id);
    if (!opened.is_ok()) return opened.status();
    role->recording_ = std::move(opened).value();
    sensors->keep_images(true);  // every recording holds the ego's camera images
    observers.push_back(role->recording_->observer());
  }
  role->once_ = std::make_shared<ego::FirstResultPerFrame>(std::move(observers));
  options.observers = {role->once_};
  role->worker_ = std::make_shared<Worker>();
  options.dispatch = [worker = role->worker_](std::function<void()> f) { worker->post(std::move(f)); };
  const uint32_t id = role->ego_id_ = options.ego_id;
  auto node = ego::EgoNode::create(*dds.bus, std::move(options), std::move(sensors));
  if (!node.is_ok()) return node.status();
  role->node_ = std::move(node).value();
  ego::EgoNode* ego = role->node_.get();
  auto wiring = sim::wire_world_feed(
      *dds.bus, vehicle, id, [worker = role->worker_, ego](const vehicle::FrameTick& tick) { worker->post([ego, tick] { ego->on_frame(tick); }); },
      [ego](pubsub::FramePathReport& report) { ego->declare_paths(report); });
  if (!wiring.is_ok()) return wiring.status();
  role->wiring_ = std::move(wiring).value();
  return role;
}

void EgoRole::run() { ego::run_until_done(*node_, *worker_, {flags_.idle_exit_s, pubsub::stop_requested}); }

nlohmann::json EgoRole::finish(const nlohmann::json& extra) {
  nlohmann::json stats = ego::ego_stats(*node_);
  stats.update(grading::grader_stats(*grader_));
  stats.update({{"ego_id", ego_id_},
                {"mode", flags_.ego.mode},
                {"bad_world_states", wiring_.feed->rejected()},
                {"repeated_frames", once_->repeated()},
                {"callback_exceptions", dds_.bus->callback_exceptions()},
                {"duplicate_copies", dds_.bus->duplicate_copies()},
                {"malformed_samples", pubsub::malformed_samples_total()},
                {"corrupt_samples", pubsub::corrupt_samples_total()}});
  if (recording_) {
    if (Status s = recording_->finish(); !s.is_ok()) spdlog::error("{}: recording: {}", dds_.name, s.message());
    stats["recording"] = recording_->stats();
  }
  stats.update(extra);
  spdlog::info("{} done: {}", dds_.name, stats.dump());
  if (!flags_.stats_path.empty()) {
    if (Status s = write_whole_file(flags_.stats_path, stats.dump(2) + "\n"); !s.is_ok()) spdlog::error("{}: {}", dds_.name, s.message());
  }
  return stats;
}

}  // namespace actformer::roles
