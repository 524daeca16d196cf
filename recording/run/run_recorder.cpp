#include "recording/run/run_recorder.h"

#include "common/protocol/messages_io.h"
#include "common/pubsub/messages.h"
#include "recording/run/bev_grids.h"
#include "recording/run/foxglove_geometry.h"
#include "recording/run/frame_names.h"
#include "recording/run/record_messages.h"

namespace actformer::recording {

namespace {

template <class Message>
std::shared_ptr<google::protobuf::Message> shared(Message&& message) {
  return std::make_shared<std::decay_t<Message>>(std::forward<Message>(message));
}

}  // namespace

RunRecorder::RunRecorder(uint32_t ego_id, std::vector<std::shared_ptr<ChannelSink>> sinks, RunRecorderOptions options)
    : ego_id_(ego_id), writer_(std::move(sinks), options) {}

RunRecorder::~RunRecorder() { flush(); }

RunRecorderCounters RunRecorder::counters() const { return writer_.counters(); }

void RunRecorder::flush() { writer_.flush(); }

void RunRecorder::add_transforms(const ego::FrameResult& result, RecordedFrame& frame) const {
  foxglove::FrameTransforms tf;
  const std::string ego = ego_frame(ego_id_);
  add_transform(kWorldFrame, ego, result.frame.world_T_ego, frame.stamp_ns, tf);
  for (const vehicle::CameraFeatures& cam : result.frame.own.cameras) {
    add_transform(ego, camera_frame(ego, cam.name), cam.camera.vehicle_T_camera, frame.stamp_ns, tf);
  }
  for (const auto& [agent, pose] : result.frame.poses) {
    const std::string vehicle = agent_frame(agent);
    add_transform(kWorldFrame, vehicle, protocol::from_msg(pose.world_T_vehicle()), frame.stamp_ns, tf);
    for (const msg::CameraInfo& info : pose.cameras()) {
      add_transform(vehicle, camera_frame(vehicle, info.name()), protocol::camera_of(info).vehicle_T_camera, frame.stamp_ns, tf);
    }
  }
  frame.items.push_back({kTransformsTopic, shared(std::move(tf)), {}, {}});
}

void RunRecorder::add_images(const ego::FrameResult& result, RecordedFrame& frame) const {
  const std::string ego = ego_frame(ego_id_);
  for (const vehicle::CameraFeatures& cam : result.frame.own.cameras) {
    if (!cam.image.empty()) frame.items.push_back({ego_topic(ego_id_, "camera/" + cam.name), nullptr, cam.image, camera_frame(ego, cam.name)});
  }
}

void RunRecorder::add_interest(const ego::FrameResult& result, RecordedFrame& frame) const {
  std::map<uint32_t, std::vector<const ego::CameraSelection*>> by_agent;
  for (const ego::CameraSelection& s : result.selections) by_agent[s.camera.agent_id].push_back(&s);
  for (const auto& [agent, cameras] : by_agent) {
    frame.items.push_back({ego_topic(ego_id_, "interest/" + agent_frame(agent)),
                           shared(interest_grid(result.grid, cameras, ego_frame(ego_id_), frame.stamp_ns)), {}, {}});
  }
}

RecordedFrame RunRecorder::compose(const ego::FrameResult& result, const config::FrameRecord& record) const {
  RecordedFrame frame;
  frame.stamp_ns = result.frame.tick.stamp_ns;
  const std::string ego = ego_frame(ego_id_);
  add_transforms(result, frame);
  add_images(result, frame);
  frame.items.push_back({ego_topic(ego_id_, "detections"), shared(box_scene(record, BoxKind::kDetection, ego, frame.stamp_ns)), {}, {}});
  frame.items.push_back({ego_topic(ego_id_, "ground_truth"), shared(box_scene(record, BoxKind::kGroundTruth, ego, frame.stamp_ns)), {}, {}});
  frame.items.push_back({ego_topic(ego_id_, "fused_bev"), shared(fused_grid(result.grid, result.fused, ego, frame.stamp_ns)), {}, {}});
  add_interest(result, frame);
  frame.items.push_back({ego_topic(ego_id_, "stats"), shared(frame_stats(record, ego_id_, frame.stamp_ns)), {}, {}});
  return frame;
}

void RunRecorder::on_frame(const ego::FrameResult& result, config::FrameRecord& record) {
  writer_.submit(std::make_shared<const RecordedFrame>(compose(result, record)));
}

}  // namespace actformer::recording
