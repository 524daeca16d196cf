#include "recording/run/record_messages.h"

#include <cmath>
#include <map>

#include "common/config/vocabulary.h"
#include "common/pubsub/messages.h"
#include "recording/run/foxglove_geometry.h"

namespace actformer::recording {
namespace {

const char* class_name(int object_class) {
  static const char* const kNames[] = {"car", "truck", "pedestrian", "cyclist"};
  return object_class >= 0 && object_class < 4 ? kNames[object_class] : "unknown";
}

void add_metadata(const std::string& key, const std::string& value, foxglove::SceneEntity& entity) {
  foxglove::KeyValuePair* kv = entity.add_metadata();
  kv->set_key(key);
  kv->set_value(value);
}

void add_box(const config::Box& box, BoxKind kind, const std::string& id, const std::string& frame_id, uint64_t stamp_ns,
             foxglove::SceneUpdate& scene) {
  foxglove::SceneEntity* entity = scene.add_entities();
  set_timestamp(stamp_ns, *entity->mutable_timestamp());
  entity->set_frame_id(frame_id);
  entity->set_id(id);
  foxglove::CubePrimitive* cube = entity->add_cubes();
  const geometry::Mat4 pose = geometry::make_transform({box.x(), box.y(), box.z()}, box.yaw());
  set_pose(pose, *cube->mutable_pose());
  cube->mutable_size()->set_x(box.length());
  cube->mutable_size()->set_y(box.width());
  cube->mutable_size()->set_z(box.height());
  if (kind == BoxKind::kDetection) {
    set_color(0.95, 0.15, 0.1, 0.3 + 0.5 * std::clamp(box.score(), 0.f, 1.f), *cube->mutable_color());
  } else {
    const double g = box.visible() ? 0.85 : 0.4;
    set_color(0.1, g, 0.1, 0.35, *cube->mutable_color());
  }
  add_metadata("class", class_name(box.object_class()), *entity);
  if (kind == BoxKind::kDetection) add_metadata("score", std::to_string(box.score()), *entity);
  if (kind == BoxKind::kGroundTruth) add_metadata("visible", box.visible() ? "true" : "false", *entity);
}

struct LinkBytes {
  uint64_t sent = 0, received = 0;
};

std::map<std::string, LinkBytes> bytes_by_peer(const config::FrameRecord& record) {
  std::map<std::string, LinkBytes> by_peer;
  for (const config::TopicBytes& b : record.bytes()) {
    LinkBytes& link = by_peer[b.peer()];
    (b.outgoing() ? link.sent : link.received) += b.payload_bytes() + b.overhead_bytes();
  }
  return by_peer;
}

void set_stages(const config::Latency& l, StageTimes& out) {
  out.set_own_sensing_ms(l.own_sensing_ms());
  out.set_pose_wait_ms(l.pose_wait_ms());
  out.set_selection_ms(l.selection_ms());
  out.set_decode_ms(l.decode_ms());
  out.set_fusion_ms(l.fusion_ms());
  out.set_head_ms(l.head_ms());
  out.set_middleware_ms(l.middleware_ms());
  out.set_total_ms(l.total_ms());
}

}  // namespace

foxglove::SceneUpdate box_scene(const config::FrameRecord& record, BoxKind kind, const std::string& ego_frame_id, uint64_t stamp_ns) {
  foxglove::SceneUpdate scene;
  foxglove::SceneEntityDeletion* clear = scene.add_deletions();
  set_timestamp(stamp_ns, *clear->mutable_timestamp());
  clear->set_type(foxglove::SceneEntityDeletion::ALL);
  const auto& boxes = kind == BoxKind::kDetection ? record.detections() : record.ground_truth();
  const char* prefix = kind == BoxKind::kDetection ? "detection_" : "truth_";
  for (int i = 0; i < boxes.size(); ++i) add_box(boxes[i], kind, prefix + std::to_string(i), ego_frame_id, stamp_ns, scene);
  return scene;
}

FrameStats frame_stats(const config::FrameRecord& record, uint32_t ego_id, uint64_t stamp_ns) {
  FrameStats stats;
  set_timestamp(stamp_ns, *stats.mutable_timestamp());
  stats.set_frame_id(record.frame_id());
  stats.set_ego_id(ego_id);
  stats.set_mode(config::name_of(config::run_mode_of(record)));
  stats.set_n_ori(record.n_ori());
  stats.set_n_act(record.n_act());
  stats.set_detections(static_cast<uint32_t>(record.detections_size()));
  stats.set_ground_truth(static_cast<uint32_t>(record.ground_truth_size()));
  set_stages(record.latency(), *stats.mutable_stages());
  const std::map<std::string, LinkBytes> links = bytes_by_peer(record);
  for (const auto& [peer, link] : links) {
    stats.set_bytes_sent(stats.bytes_sent() + link.sent);
    stats.set_bytes_received(stats.bytes_received() + link.received);
  }
  for (const config::PartnerOutcome& p : record.partners()) {
    PartnerFrameStats* out = stats.add_partners();
    out->set_agent_id(p.agent_id());
    out->set_outcome(config::outcome_label(p));
    out->set_fused(config::outcome_kind(p) == config::OUTCOME_OK);
    if (auto it = links.find(pubsub::agent_node_name(p.agent_id())); it != links.end()) {
      out->set_bytes_sent(it->second.sent);
      out->set_bytes_received(it->second.received);
    }
    out->set_latency_ms(p.has_request_to_response_ms() ? p.request_to_response_ms() : -1);
    out->set_n_ori(p.n_ori());
    out->set_n_act(p.n_act());
    out->set_decode_ms(p.decode_ms());
    out->set_agent_queue_ms(p.agent_queue_ms());
    out->set_agent_serve_ms(p.agent_serve_ms());
  }
  return stats;
}

uint64_t record_stamp_ns(const config::FrameRecord& record) {
  return record.wall_time_ns() > 0 ? static_cast<uint64_t>(record.wall_time_ns()) : 0;
}

}  // namespace actformer::recording
