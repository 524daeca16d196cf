#include "ego/frame_outputs.h"

#include <chrono>

#include "ego/camera_sampling.h"

namespace actformer::ego {

std::vector<CameraSamples> own_samples(const geometry::BevGridSpec& grid, const FrameState& f, const features::FeatureModel& own_model) {
  std::vector<CameraSamples> out;
  for (std::size_t i = 0; i < f.own_selections.size() && i < f.own.cameras.size(); ++i) {
    const CameraSelection& sel = f.own_selections[i];
    auto samples = sample_camera(grid, f.own.cameras[i], f.world_T_ego, f.world_T_ego, sel.hits.cells, sel.hits.ref_valid, own_model, 0);
    if (samples) out.push_back(std::move(*samples));
  }
  return out;
}

msg::Detections detections_message(uint32_t ego_id, uint64_t frame_id, const std::vector<BevBox>& boxes) {
  msg::Detections detections;
  detections.ego_id(ego_id);
  detections.frame_id(frame_id);
  std::vector<msg::DetectedBox> out;
  for (const BevBox& b : boxes) {
    msg::DetectedBox d;
    d.object_class(static_cast<msg::ObjectClass>(b.object_class));
    d.center({b.center.x(), b.center.y(), b.center.z()});
    d.size({b.size.x(), b.size.y(), b.size.z()});
    d.yaw(b.yaw);
    d.score(b.score);
    out.push_back(d);
  }
  detections.boxes(std::move(out));
  return detections;
}

std::vector<BevBox> boxes_of(const msg::Detections& detections) {
  std::vector<BevBox> boxes;
  for (const msg::DetectedBox& d : detections.boxes()) {
    BevBox b;
    b.object_class = static_cast<int>(d.object_class());
    b.center = Eigen::Vector3f(d.center()[0], d.center()[1], d.center()[2]);
    b.size = Eigen::Vector3f(d.size()[0], d.size()[1], d.size()[2]);
    b.yaw = d.yaw();
    b.score = d.score();
    boxes.push_back(b);
  }
  return boxes;
}

config::Box to_record(const BevBox& b, bool visible) {
  config::Box r;
  r.set_object_class(b.object_class);
  r.set_x(b.center.x());
  r.set_y(b.center.y());
  r.set_z(b.center.z());
  r.set_length(b.size.x());
  r.set_width(b.size.y());
  r.set_height(b.size.z());
  r.set_yaw(b.yaw);
  r.set_score(b.score);
  r.set_visible(visible);
  return r;
}

namespace {

void add_stage_times(const FrameState& f, uint32_t agent, config::PartnerOutcome& p) {
  if (const auto it = f.budget_bytes.find(agent); it != f.budget_bytes.end()) p.set_budget_bytes(it->second);
  if (const auto it = f.decode_ms.find(agent); it != f.decode_ms.end()) p.set_decode_ms(it->second);
  if (const auto it = f.clocks.find(agent); it != f.clocks.end()) {
    p.set_clock_offset_ms(it->second.offset_ms);
    p.set_clock_uncertainty_ms(it->second.uncertainty_ms);
    p.set_clock_samples(static_cast<uint32_t>(it->second.exchanges));
  }
  if (const auto it = f.pending.find(agent); it != f.pending.end()) {
    const PartnerAnswer& a = it->second.answer;
    p.set_cameras_asked(static_cast<uint32_t>(a.wanted.size()));
    p.set_cameras_received(static_cast<uint32_t>(a.held.size()));
    p.set_reasks(a.reasks());
    p.set_parts_recovered(a.recovered);
    p.set_duplicate_parts(a.duplicates);
  }
  const auto it = f.agent_timing.find(agent);
  if (it == f.agent_timing.end()) return;
  const msg::AgentTiming& t = it->second;
  p.set_agent_render_ms(t.render_ms());
  p.set_agent_backbone_ms(t.backbone_ms());
  p.set_agent_pose_publish_ms(t.pose_publish_ms());
  p.set_agent_queue_ms(t.queue_ms());
  p.set_agent_serve_ms(t.serve_ms());
}

void add_partners(const FrameState& f, const RecordInputs& in, config::FrameRecord& record) {
  uint64_t ori = 0, act = 0;
  for (uint32_t agent : *in.partners) {
    if (!in.asks_partners) break;
    config::PartnerOutcome* p = record.add_partners();
    p->set_agent_id(agent);
    const auto outcome = f.outcome.find(agent);
    if (outcome == f.outcome.end()) config::set_outcome(*p, config::OUTCOME_NOT_ASKED);
    else config::set_outcome(*p, outcome->second.kind, outcome->second.detail);
    p->set_request_to_response_ms(f.latency_ms.count(agent) ? f.latency_ms.at(agent) : -1.0);
    add_stage_times(f, agent, *p);
    uint64_t a_ori = 0, a_act = 0;
    for (const CameraSelection& s : f.selections) {
      if (s.camera.agent_id != agent) continue;
      a_ori += s.hits.cells.size();
      a_act += s.kept_cells.size();
    }
    p->set_n_ori(a_ori);
    p->set_n_act(a_act);
    ori += a_ori;
    act += a_act;
  }
  uint64_t own_pairs = 0;
  for (const CameraSelection& s : f.own_selections) own_pairs += s.hits.cells.size();
  record.set_n_ori_partners(ori);
  record.set_n_act_partners(act);
  record.set_n_ori(own_pairs + ori);
  record.set_n_act(own_pairs + act);
}

}  // namespace

config::FrameRecord build_record(const FrameState& f, const RecordInputs& in) {
  config::FrameRecord record;
  record.set_mode(config::name_of(in.mode));
  record.set_run_mode(in.mode);
  if (in.mode == config::MODE_ACTIVE) record.set_selector(in.selector);
  record.set_n_cars(static_cast<uint32_t>(in.partners->size() + 1));  // the cars of the run, whatever the mode uses
  record.set_frame_id(f.tick.frame_id);
  record.set_wall_time_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  add_partners(f, in, record);
  for (const auto& [key, count] : in.bytes) {
    config::TopicBytes* b = record.add_bytes();
    b->set_topic(key.topic);
    b->set_peer(key.peer);
    b->set_outgoing(key.direction == accounting::Direction::kSent);
    b->set_samples(count.samples);
    b->set_payload_bytes(count.payload_bytes);
    b->set_overhead_bytes(count.overhead_bytes);
  }
  config::Latency* latency = record.mutable_latency();
  latency->set_own_sensing_ms(f.own_sensing_ms);
  latency->set_own_render_ms(f.own.timing.render_ms);
  latency->set_own_backbone_ms(f.own.timing.backbone_ms);
  latency->set_pose_wait_ms(f.pose_wait_ms);
  latency->set_selection_ms(f.selection_ms);
  double decode_ms = 0;
  for (const auto& [agent, ms] : f.decode_ms) decode_ms += ms;
  latency->set_decode_ms(decode_ms);
  latency->set_fusion_ms(in.fusion_ms);
  latency->set_head_ms(in.head_ms);
  latency->set_middleware_ms(in.middleware_ms);
  latency->set_total_ms(in.total_ms);
  for (const BevBox& b : *in.boxes) *record.add_detections() = to_record(b, true);
  return record;
}

}  // namespace actformer::ego
