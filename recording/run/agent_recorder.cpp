#include "recording/run/agent_recorder.h"

#include "recording/run/foxglove_geometry.h"
#include "recording/run/frame_names.h"

namespace actformer::recording {
namespace {

FrameWriterOptions in_background(FrameWriterOptions options) {
  options.background = true;
  return options;
}

}  // namespace

AgentRecorder::AgentRecorder(uint32_t agent_id, std::vector<std::shared_ptr<ChannelSink>> sinks, FrameWriterOptions options)
    : agent_id_(agent_id), writer_(std::move(sinks), in_background(options)) {}

void AgentRecorder::on_frame(const vehicle::FrameTick& tick, const vehicle::FrameFeatures& frame) {
  auto recorded = std::make_shared<RecordedFrame>();
  recorded->frame_id = tick.frame_id;
  recorded->stamp_ns = tick.stamp_ns;
  const std::string own = agent_own_frame(agent_id_);
  auto tf = std::make_shared<foxglove::FrameTransforms>();
  add_transform(kWorldFrame, own, frame.world_T_vehicle, tick.stamp_ns, *tf);
  for (const vehicle::CameraFeatures& cam : frame.cameras) {
    add_transform(own, camera_frame(own, cam.name), cam.camera.vehicle_T_camera, tick.stamp_ns, *tf);
  }
  recorded->items.push_back({agent_topic(agent_id_, "tf"), std::move(tf), {}, {}});
  for (const vehicle::CameraFeatures& cam : frame.cameras) {
    if (!cam.image.empty()) recorded->items.push_back({agent_topic(agent_id_, "camera/" + cam.name), nullptr, cam.image, camera_frame(own, cam.name)});
  }
  writer_.submit(std::move(recorded));
}

}  // namespace actformer::recording
