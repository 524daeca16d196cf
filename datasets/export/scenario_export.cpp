#include "datasets/export/scenario_export.h"

#include <memory>

#include "datasets/open_dataset.h"
#include "datasets/opv2v_writer.h"
#include "datasets/v2x_sim_writer.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/sensors/simulated_sensors.h"

namespace actformer::datasets {
namespace {

BoxClass box_class_of(sim::ActorClass c) {
  switch (c) {
    case sim::ActorClass::kCar: return BoxClass::kCar;
    case sim::ActorClass::kTruck: return BoxClass::kTruck;
    case sim::ActorClass::kPedestrian: return BoxClass::kPedestrian;
    case sim::ActorClass::kCyclist: return BoxClass::kCyclist;
  }
  return BoxClass::kOther;
}

}  // namespace

std::vector<RecordedBox> recorded_boxes_of(const std::vector<sim::ActorBox>& actors) {
  std::vector<RecordedBox> boxes;
  for (const sim::ActorBox& a : actors) {
    RecordedBox box;
    box.instance = std::to_string(a.id);
    box.object_class = box_class_of(a.actor_class);
    box.category = nuscenes_category_of(box.object_class);
    box.center = a.center;
    box.size = a.size;
    box.yaw = a.yaw;
    box.speed_mps = a.velocity.norm();
    boxes.push_back(std::move(box));
  }
  return boxes;
}

Result<ExportSummary> export_scenario(const ExportOptions& o) {
  if (o.frames < 1) return Status::invalid_argument("--frames must be at least 1, got " + std::to_string(o.frames));
  if (o.out.empty()) return Status::invalid_argument("--out must name the dataset folder");
  if (o.scene_number < 0) return Status::invalid_argument("--scene-number must not be negative");
  auto scenario = sim::load_scenario(o.scenario);
  if (!scenario.is_ok()) return scenario.status();
  auto world = sim::World::create(*scenario);
  if (!world.is_ok()) return world.status();
  const int vehicles = scenario->connected().count();
  const std::string collection = o.collection.empty() ? default_collection(o.format) : o.collection;

  auto history = std::make_shared<sim::WorldHistory>(2);
  std::vector<std::unique_ptr<sim::SimulatedCameras>> cameras;
  for (int k = 0; k < vehicles; ++k) cameras.push_back(std::make_unique<sim::SimulatedCameras>(*scenario, static_cast<uint32_t>(k), history));
  V2xSimWriter v2x_sim(o.out, collection, o.scene_number, o.png ? ImageEncoding::kPng : ImageEncoding::kJpeg, scenario->name());
  Opv2vWriter opv2v(o.out, collection, o.scenario_folder);

  ExportSummary summary{0, vehicles, 0};
  for (int f = 0; f < o.frames; ++f) {
    if (f > 0) world->step();
    auto frame = std::make_shared<sim::WorldFrame>();
    frame->frame_id = world->frame_id();
    frame->sim_time_ns = world->sim_time_ns();
    frame->actors = world->actors();
    history->push(frame);
    std::vector<vehicle::CameraFrame> grabbed;
    for (int k = 0; k < vehicles; ++k) {
      auto camera_frame = cameras[static_cast<std::size_t>(k)]->grab({frame->frame_id, frame->sim_time_ns, false, 0});
      if (!camera_frame.is_ok()) return camera_frame.status();
      summary.images += static_cast<int>(camera_frame->cameras.size());
      grabbed.push_back(std::move(camera_frame).value());
    }
    const std::vector<RecordedBox> boxes = recorded_boxes_of(frame->actors);
    Status written;
    if (o.format == DatasetFormat::kV2xSim) {
      std::vector<AgentCapture> agents;
      for (int k = 0; k < vehicles; ++k) agents.push_back({static_cast<uint32_t>(k + 1), &grabbed[static_cast<std::size_t>(k)]});
      written = v2x_sim.add_sample(static_cast<uint64_t>(f), agents, boxes);
    } else {
      std::vector<CavCapture> cavs;
      for (int k = 0; k < vehicles; ++k) {
        cavs.push_back({static_cast<uint32_t>(k), &grabbed[static_cast<std::size_t>(k)], frame->actors[static_cast<std::size_t>(k)].velocity.norm()});
      }
      written = opv2v.add_frame(2 * static_cast<uint64_t>(f), cavs, boxes);
    }
    if (!written.is_ok()) return written;
    ++summary.frames;
  }
  if (o.format == DatasetFormat::kV2xSim) {
    const Status finished = v2x_sim.finish();
    if (!finished.is_ok()) return finished;
  }
  return summary;
}

}  // namespace actformer::datasets
