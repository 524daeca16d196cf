#include "agent/agent_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "agent/response_parts.h"
#include "common/core/guarded.h"
#include "common/protocol/messages_io.h"
#include "common/vehicle/vehicle_clock.h"

namespace actformer::agent {

AgentNode::AgentNode(pubsub::Bus& bus, AgentOptions options, std::shared_ptr<vehicle::SensorSource> sensors)
    : bus_(bus), options_(std::move(options)), sensors_(std::move(sensors)), ring_(options_.ring_frames), server_(options_.agent_id) {
  if (!options_.clock_ns) options_.clock_ns = vehicle::system_clock_ns;
}

AgentNode::~AgentNode() {
  request_sub_.reset();  // no request arrives any more
  queue_.stop();
  if (serving_thread_.joinable()) serving_thread_.join();
}

Result<std::unique_ptr<AgentNode>> AgentNode::create(pubsub::Bus& bus, AgentOptions options,
                                                     std::shared_ptr<vehicle::SensorSource> sensors) {
  if (options.ring_frames == 0) return Status::invalid_argument("the frame ring needs at least one frame");
  if (!sensors) return Status::invalid_argument("the agent needs a sensor source");
  std::unique_ptr<AgentNode> node(new AgentNode(bus, std::move(options), std::move(sensors)));
  if (Status s = node->open(); !s.is_ok()) return s;
  return node;
}

Status AgentNode::open() {
  auto pose = bus_.publisher(pubsub::topics::kAgentPose);
  if (!pose.is_ok()) return pose.status();
  pose_writer_.emplace(std::move(pose).value());
  for (uint32_t ego : options_.egos) {
    if (response_writer(ego) == nullptr) return Status::transport("cannot open the response topic of ego " + std::to_string(ego));
  }
  if (options_.threaded) {
    perception_ = std::make_unique<Worker>(/*keep_latest=*/true);
    serving_thread_ = std::thread([this] { serve_queue(); });
  }
  auto requests = bus_.subscribe(pubsub::topics::query_request_for(options_.agent_id),
                                 [this](const msg::QueryRequest& r, const pubsub::SampleInfo&) { on_request(r); });
  if (!requests.is_ok()) return requests.status();
  request_sub_.emplace(std::move(requests).value());
  return Status::ok();
}

void AgentNode::declare_paths(pubsub::FramePathReport& report) {
  for (uint32_t ego : options_.egos) {
    const std::string peer = pubsub::ego_node_name(ego);
    report.writes(pubsub::topics::kAgentPose.name, peer, pubsub::readers_of(*pose_writer_));
    report.reads(pubsub::topics::query_request_for(options_.agent_id).name, peer, pubsub::writers_of(*request_sub_));
    report.writes(pubsub::topics::feature_response_for(ego).name, peer, pubsub::readers_of(*response_writer(ego)));
  }
}

void AgentNode::on_frame(const vehicle::FrameTick& tick) {
  if (!perception_) return perceive(tick);
  counters_.frames_skipped += perception_->post([this, tick] { perceive(tick); });
}

void AgentNode::on_request(const msg::QueryRequest& request) {
  const Stopwatch received;
  const int64_t received_stamp_ns = options_.clock_ns();  // t1
  {
    std::lock_guard lock(serving_mutex_);
    if (EgoServing* ego = serving_of(request.ego_id())) {
      ++ego->requests;
      ego->repeats += request.attempt() > 0 ? 1 : 0;
    }
  }
  if (!serving_thread_.joinable()) {
    return serve(request, received, received_stamp_ns, RequestQueue::deadline_of(request, RequestQueue::Clock::now()));
  }
  if (const auto dropped = queue_.push(request, received, RequestQueue::Clock::now(), received_stamp_ns)) {
    std::lock_guard lock(serving_mutex_);
    if (EgoServing* ego = serving_of(dropped->request.ego_id())) ++ego->dropped_full;
  }
}

void AgentNode::serve_queue() {
  while (auto item = queue_.pop()) {
    const double waited = item->received.elapsed();
    const bool late = RequestQueue::Clock::now() > item->deadline;
    uint64_t late_before = 0;
    {
      std::lock_guard lock(serving_mutex_);
      if (EgoServing* ego = serving_of(item->request.ego_id())) {
        ego->wait_ms_total += waited;
        ego->wait_ms_max = std::max(ego->wait_ms_max, waited);
        late_before = ego->dropped_late;
        ego->dropped_late += late ? 1 : 0;
      }
    }
    if (late) {
      if (late_before >= 3) continue;  // the first few are logged, all are counted
      spdlog::info("agent {}: request {} of ego {} for frame {} waited {:.0f} ms, past its {} ms: dropped", options_.agent_id,
                   item->request.request_id(), item->request.ego_id(), item->request.frame_id(), waited, item->request.answer_within_ms());
      continue;
    }
    serve(item->request, item->received, item->received_stamp_ns, item->deadline);
  }
}

EgoServing* AgentNode::serving_of(uint32_t ego_id) {
  if (!serving_.count(ego_id) && serving_.size() >= options_.max_egos) return nullptr;
  return &serving_[ego_id];
}

std::map<uint32_t, EgoServing> AgentNode::serving_by_ego() const {
  std::lock_guard lock(serving_mutex_);
  return serving_;
}

void AgentNode::perceive(const vehicle::FrameTick& tick) {
  guarded("agent frame", counters_.handler_exceptions, [&] {
    auto features = sensors_->capture(tick);
    if (!features.is_ok()) {
      ++counters_.capture_failures;
      spdlog::error("agent {}: no features for frame {}: {}", options_.agent_id, tick.frame_id, features.status().message());
      return;
    }
    auto frame = std::make_shared<vehicle::FrameFeatures>(std::move(features).value());
    ring_.push(frame);
    ++counters_.frames;
    announce(frame->frame_id);
    Stopwatch publish;
    if (Status s = pose_writer_->write(pose_message(*frame)); !s.is_ok()) spdlog::warn("agent {}: {}", options_.agent_id, s.message());
    note_pose_publish(frame->frame_id, publish.elapsed());
    if (options_.on_captured) options_.on_captured(tick, *frame);
    if (tick.last_frame) saw_last_frame_ = true;
  });
}

void AgentNode::serve(const msg::QueryRequest& request, Stopwatch since_received, int64_t received_stamp_ns,
                      RequestQueue::Clock::time_point deadline) {
  guarded("agent request", counters_.handler_exceptions, [&] {
    const double queue_ms = since_received.lap();
    ++counters_.requests;
    if (!announced(request.frame_id())) {
      if (counters_.stale_requests++ < 3) {
        spdlog::info("agent {}: request {} of ego {} for frame {} is stale (not announced since this agent started); dropped",
                     options_.agent_id, request.request_id(), request.ego_id(), request.frame_id());
      }
      return;
    }
    msg::FeatureResponse response = server_.serve(request, ring_);  // a re-ask too: from the ring, nothing captured again
    response.timing(timing_of(request.frame_id(), queue_ms, since_received.elapsed()));
    response.request_sent_stamp_ns(request.sent_stamp_ns());
    response.request_received_stamp_ns(received_stamp_ns);
    pubsub::Publisher<msg::FeatureResponse>* writer = response_writer(request.ego_id(), request.answer_within_ms());
    if (writer == nullptr) return;
    std::vector<msg::FeatureResponse> parts = split_into_parts(std::move(response));
    uint64_t written = 0;
    for (msg::FeatureResponse& part : parts) {  // in ascending part order (response_parts.h)
      if (RequestQueue::Clock::now() > deadline) break;  // its ego has given up: the rest is not written
      part.sent_stamp_ns(options_.clock_ns());  // t2: as late as the write allows
      if (Status s = writer->write(part); !s.is_ok()) spdlog::warn("agent {}: {}", options_.agent_id, s.message());
      ++written;
    }
    if (written == 0) return note_expired(request);
    std::lock_guard lock(serving_mutex_);
    if (EgoServing* ego = serving_of(request.ego_id())) {
      ++ego->served;
      ego->parts_written += written;
      ego->parts_expired += parts.size() - written;
      ego->repeats_served += request.attempt() > 0 ? 1 : 0;
    }
  });
}

void AgentNode::note_expired(const msg::QueryRequest& request) {
  uint64_t before = 0;
  {
    std::lock_guard lock(serving_mutex_);
    EgoServing* ego = serving_of(request.ego_id());
    if (ego == nullptr) return;
    before = ego->expired_unsent++;
  }
  if (before < 3) {
    spdlog::info("agent {}: request {} of ego {} for frame {} was served past its {} ms: not written", options_.agent_id,
                 request.request_id(), request.ego_id(), request.frame_id(), request.answer_within_ms());
  }
}

msg::AgentTiming AgentNode::timing_of(uint64_t frame_id, double queue_ms, double serve_ms) const {
  msg::AgentTiming timing;
  if (const auto frame = ring_.find(frame_id)) {
    timing.render_ms(static_cast<float>(frame->timing.render_ms));
    timing.backbone_ms(static_cast<float>(frame->timing.backbone_ms));
  }
  {
    std::lock_guard lock(pose_publish_mutex_);
    if (const auto it = pose_publish_ms_.find(frame_id); it != pose_publish_ms_.end()) timing.pose_publish_ms(static_cast<float>(it->second));
  }
  timing.queue_ms(static_cast<float>(queue_ms));
  timing.serve_ms(static_cast<float>(serve_ms));
  return timing;
}

void AgentNode::note_pose_publish(uint64_t frame_id, double ms) {
  std::lock_guard lock(pose_publish_mutex_);
  if (!pose_publish_ms_.empty() && frame_id <= pose_publish_ms_.rbegin()->first) pose_publish_ms_.clear();  // frames went back
  pose_publish_ms_[frame_id] = ms;
  while (pose_publish_ms_.size() > options_.ring_frames) pose_publish_ms_.erase(pose_publish_ms_.begin());
}

void AgentNode::announce(uint64_t frame_id) {
  std::lock_guard lock(announced_mutex_);
  if (!announced_ || frame_id < announced_->second) announced_.emplace(frame_id, frame_id);
  announced_->second = frame_id;
}

bool AgentNode::announced(uint64_t frame_id) const {
  std::lock_guard lock(announced_mutex_);
  return announced_ && frame_id >= announced_->first && frame_id <= announced_->second;
}

msg::AgentPose AgentNode::pose_message(const vehicle::FrameFeatures& frame) const {
  msg::AgentPose pose;
  pose.agent_id(options_.agent_id);
  pose.frame_id(frame.frame_id);
  pose.capture_stamp_ns(frame.capture_stamp_ns);
  pose.world_T_vehicle(protocol::to_msg(frame.world_T_vehicle));
  std::vector<msg::CameraInfo> cameras;
  for (const vehicle::CameraFeatures& cam : frame.cameras) {
    cameras.push_back(protocol::camera_info(cam.camera_id, cam.name, cam.camera, cam.stride, cam.served_channels(), msg::CODEC_FP16));
  }
  pose.cameras(std::move(cameras));
  pose.feature_model(options_.feature_model);
  pose.feature_model_digest(options_.feature_model_digest);
  return pose;
}

pubsub::Publisher<msg::FeatureResponse>* AgentNode::response_writer(uint32_t ego_id, uint32_t lifespan_ms) {
  pubsub::Publisher<msg::FeatureResponse>* writer = response_writer(ego_id);
  if (writer == nullptr) return nullptr;
  std::lock_guard lock(response_mutex_);
  const auto known = response_lifespan_ms_.try_emplace(ego_id, 0).first;
  if (known->second == lifespan_ms) return writer;
  if (Status s = writer->set_lifespan(std::chrono::milliseconds(lifespan_ms)); !s.is_ok()) {
    spdlog::warn("agent {}: responses to ego {} keep their lifespan: {}", options_.agent_id, ego_id, s.message());
  }
  known->second = lifespan_ms;  // tried once per change, not per request
  return writer;
}

pubsub::Publisher<msg::FeatureResponse>* AgentNode::response_writer(uint32_t ego_id) {
  std::lock_guard lock(response_mutex_);
  if (!response_writers_.count(ego_id) && response_writers_.size() >= options_.max_egos) {
    ++counters_.dropped_unknown_ego;
    spdlog::warn("agent {}: request from ego {} dropped: already serving {} egos", options_.agent_id, ego_id, options_.max_egos);
    return nullptr;
  }
  auto& writer = response_writers_[ego_id];
  if (!writer) {
    auto opened = bus_.publisher(pubsub::topics::feature_response_for(ego_id));
    if (!opened.is_ok()) {
      response_writers_.erase(ego_id);
      spdlog::error("agent {}: {}", options_.agent_id, opened.status().message());
      return nullptr;
    }
    writer = std::make_unique<pubsub::Publisher<msg::FeatureResponse>>(std::move(opened).value());
  }
  return writer.get();
}

}  // namespace actformer::agent
