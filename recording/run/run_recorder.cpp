#include "recording/run/run_recorder.h"

#include <spdlog/spdlog.h>

#include "common/protocol/messages_io.h"
#include "common/pubsub/messages.h"
#include "recording/run/bev_grids.h"
#include "recording/run/foxglove_geometry.h"
#include "recording/run/frame_names.h"
#include "recording/run/record_messages.h"

namespace actformer::recording {

namespace {

std::vector<ChannelSink*> borrowed(const std::vector<std::shared_ptr<ChannelSink>>& sinks) {
  std::vector<ChannelSink*> out;
  for (const auto& sink : sinks) out.push_back(sink.get());
  return out;
}

}  // namespace

RunRecorder::RunRecorder(uint32_t ego_id, std::vector<std::shared_ptr<ChannelSink>> sinks, ImageEncoding images)
    : ego_id_(ego_id), sinks_(std::move(sinks)), channels_(borrowed(sinks_)), images_(images) {}

RunRecorderCounters RunRecorder::counters() const {
  return {frames_, channels_.counters().messages, channels_.counters().write_errors + image_errors_};
}

void RunRecorder::publish(const std::string& topic, const google::protobuf::Message& message, uint64_t stamp_ns) {
  const Status published = channels_.publish(topic, message, stamp_ns);
  if (!published.is_ok() && !failure_logged_) {
    failure_logged_ = true;
    spdlog::warn("recording: {}: {}", topic, published.message());
  }
}

void RunRecorder::publish_transforms(const ego::FrameResult& result, uint64_t stamp_ns) {
  foxglove::FrameTransforms tf;
  const std::string ego = ego_frame(ego_id_);
  add_transform(kWorldFrame, ego, result.frame.world_T_ego, stamp_ns, tf);
  for (const vehicle::CameraFeatures& cam : result.frame.own.cameras) {
    add_transform(ego, camera_frame(ego, cam.name), cam.camera.vehicle_T_camera, stamp_ns, tf);
  }
  for (const auto& [agent, pose] : result.frame.poses) {
    const std::string vehicle = agent_frame(agent);
    add_transform(kWorldFrame, vehicle, protocol::from_msg(pose.world_T_vehicle()), stamp_ns, tf);
    for (const msg::CameraInfo& info : pose.cameras()) {
      add_transform(vehicle, camera_frame(vehicle, info.name()), protocol::camera_of(info).vehicle_T_camera, stamp_ns, tf);
    }
  }
  publish(kTransformsTopic, tf, stamp_ns);
}

void RunRecorder::publish_images(const ego::FrameResult& result, uint64_t stamp_ns) {
  const std::string ego = ego_frame(ego_id_);
  for (const vehicle::CameraFeatures& cam : result.frame.own.cameras) {
    if (cam.image.empty()) continue;
    auto image = jpeg_image(cam.image, images_, camera_frame(ego, cam.name), stamp_ns);
    if (!image.is_ok()) {
      ++image_errors_;
      continue;
    }
    publish(ego_topic(ego_id_, "camera/" + cam.name), *image, stamp_ns);
  }
}

void RunRecorder::publish_interest(const ego::FrameResult& result, uint64_t stamp_ns) {
  std::map<uint32_t, std::vector<const ego::CameraSelection*>> by_agent;
  for (const ego::CameraSelection& s : result.selections) by_agent[s.camera.agent_id].push_back(&s);
  for (const auto& [agent, cameras] : by_agent) {
    publish(ego_topic(ego_id_, "interest/" + agent_frame(agent)), interest_grid(result.grid, cameras, ego_frame(ego_id_), stamp_ns),
            stamp_ns);
  }
}

void RunRecorder::on_frame(const ego::FrameResult& result, config::FrameRecord& record) {
  const uint64_t stamp_ns = result.frame.tick.stamp_ns;
  const std::string ego = ego_frame(ego_id_);
  publish_transforms(result, stamp_ns);
  publish_images(result, stamp_ns);
  publish(ego_topic(ego_id_, "detections"), box_scene(record, BoxKind::kDetection, ego, stamp_ns), stamp_ns);
  publish(ego_topic(ego_id_, "ground_truth"), box_scene(record, BoxKind::kGroundTruth, ego, stamp_ns), stamp_ns);
  publish(ego_topic(ego_id_, "fused_bev"), fused_grid(result.grid, result.fused, ego, stamp_ns), stamp_ns);
  publish_interest(result, stamp_ns);
  publish(ego_topic(ego_id_, "stats"), frame_stats(record, ego_id_, stamp_ns), stamp_ns);
  ++frames_;
}

}  // namespace actformer::recording
