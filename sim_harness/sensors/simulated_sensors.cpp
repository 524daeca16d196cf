#include "sim_harness/sensors/simulated_sensors.h"

#include "common/config/scenario_loader.h"
#include "common/core/stopwatch.h"
#include "sim_harness/render/camera_effects.h"

namespace actformer::sim {

VehicleRenderer::VehicleRenderer(const config::Scenario& scenario, uint32_t vehicle_id, std::shared_ptr<const WorldHistory> history)
    : vehicle_id_(vehicle_id),
      history_(std::move(history)),
      town_(build_town(scenario.town(), scenario.seed())),
      renderer_(town_, appearance_for_scene(scenario.seed())),
      rig_(config::camera_rig_of(scenario)),
      names_(config::camera_names_of(scenario)) {}

Result<VehicleRenderer::Rendered> VehicleRenderer::render(uint64_t frame_id) const {
  Rendered out;
  out.world = history_->find(frame_id);
  if (!out.world) return Status::not_found("frame " + std::to_string(frame_id) + " is not in the world history");
  if (out.world->actors.size() <= vehicle_id_) return Status::invalid_argument("frame lacks vehicle " + std::to_string(vehicle_id_));
  out.world_T_vehicle = vehicle_pose_of(out.world->actors[vehicle_id_]);
  renderer_.render_rig(rig_, out.world_T_vehicle, out.world->actors, vehicle_id_, out.buffers);
  return out;
}

void VehicleRenderer::apply_camera_effects(uint64_t frame_id, Rendered& rendered) const {
  for (std::size_t i = 0; i < rendered.buffers.size(); ++i) {
    CameraBuffers& b = rendered.buffers[i];
    sim::apply_camera_effects(appearance(), camera_image_stream(vehicle_id_, frame_id, static_cast<uint32_t>(i)), b.depth, b.rgb);
  }
}

Result<VehicleRenderer::Rendered> VehicleRenderer::render_camera_images(uint64_t frame_id) const {
  auto rendered = render(frame_id);
  if (rendered.is_ok()) apply_camera_effects(frame_id, *rendered);
  return rendered;
}

RenderedFrame VehicleRenderer::backbone_input(const Rendered& rendered) const {
  RenderedFrame input;
  input.vehicle_id = vehicle_id_;
  input.frame_id = rendered.world->frame_id;
  input.actors = &rendered.world->actors;
  for (std::size_t i = 0; i < rig_.size(); ++i) {
    input.views.push_back({static_cast<uint32_t>(i), names_[i], rig_[i], rendered.world_T_vehicle * rig_[i].vehicle_T_camera, &rendered.buffers[i]});
  }
  return input;
}

Result<vehicle::CameraFrame> SimulatedCameras::grab(const vehicle::FrameTick& tick) {
  auto rendered = renderer_.render_camera_images(tick.frame_id);
  if (!rendered.is_ok()) return rendered.status();
  vehicle::CameraFrame frame;
  frame.frame_id = tick.frame_id;
  frame.capture_stamp_ns = rendered->world->sim_time_ns;
  frame.world_T_vehicle = rendered->world_T_vehicle;
  for (std::size_t i = 0; i < renderer_.rig().size(); ++i) {
    frame.cameras.push_back({static_cast<uint32_t>(i), renderer_.names()[i], renderer_.rig()[i], rendered->buffers[i].rgb});
  }
  return frame;
}

Result<vehicle::FrameFeatures> SimulatedSensors::capture(const vehicle::FrameTick& tick) {
  Stopwatch watch;
  auto rendered = renderer_.render(tick.frame_id);
  if (!rendered.is_ok()) return rendered.status();
  const double render_ms = watch.lap();
  auto cameras = backbone_.run(renderer_.backbone_input(*rendered));
  if (!cameras.is_ok()) return cameras.status();
  vehicle::FrameFeatures frame;
  frame.frame_id = tick.frame_id;
  frame.capture_stamp_ns = rendered->world->sim_time_ns;
  frame.world_T_vehicle = rendered->world_T_vehicle;
  frame.cameras = std::move(cameras).value();
  frame.timing = {render_ms, watch.lap()};
  if (keep_images_.load()) {
    for (std::size_t i = 0; i < frame.cameras.size() && i < rendered->buffers.size(); ++i) frame.cameras[i].image = rendered->buffers[i].rgb;
  }
  return frame;
}

}  // namespace actformer::sim
