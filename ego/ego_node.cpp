#include "ego/ego_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/codec/feature_codec.h"
#include "common/core/guarded.h"
#include "common/core/stopwatch.h"
#include "common/protocol/messages_io.h"
#include "common/vehicle/vehicle_clock.h"
#include "ego/detection_head.h"
#include "ego/frame_outputs.h"

namespace actformer::ego {

namespace {

int64_t steady_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

EgoNode::EgoNode(pubsub::Bus& bus, EgoOptions options, SelectorChoice selector, std::shared_ptr<vehicle::SensorSource> sensors)
    : bus_(bus),
      options_(std::move(options)),
      selector_(std::move(selector)),
      sensors_(std::move(sensors)),
      poses_(options_.pose_window_frames),
      budget_(options_.budget, options_.frame_deadline_ms),
      reask_(options_.reask, options_.frame_deadline_ms),
      age_gate_(options_.max_partner_age_ms, options_.max_clock_offset_ms) {
  if (!options_.now_ns) options_.now_ns = steady_now;
  if (!options_.clock_ns) options_.clock_ns = vehicle::system_clock_ns;
  if (!options_.dispatch) options_.dispatch = [](std::function<void()> f) { f(); };
  if (selector_.head) query_terms_.emplace(*selector_.head, options_.grid, query_embedding());
}

EgoNode::~EgoNode() = default;

Result<std::unique_ptr<EgoNode>> EgoNode::create(pubsub::Bus& bus, EgoOptions options,
                                                 std::shared_ptr<vehicle::SensorSource> sensors) {
  if (std::find(options.partners.begin(), options.partners.end(), options.ego_id) != options.partners.end()) {
    return Status::invalid_argument("the ego cannot be its own partner");
  }
  if (Status s = options.grid.validate(); !s.is_ok()) return s;
  if (!options.model.basis) return Status::invalid_argument("the ego needs a feature model");
  if (!sensors) return Status::invalid_argument("the ego needs a sensor source");
  if (options.codec == msg::CODEC_PROJECTED && !options.model.projection) {
    return Status::invalid_argument("codec projected: the feature model '" + options.model.name() + "' has no projection (actformer_fit_projection makes one)");
  }
  auto selector = choose_selector(options.selector, static_cast<int>(query_embedding().rows()));
  if (!selector.is_ok()) return selector.status();
  std::unique_ptr<EgoNode> node(new EgoNode(bus, std::move(options), std::move(selector).value(), std::move(sensors)));
  if (Status s = node->open(); !s.is_ok()) return s;
  return node;
}

Status EgoNode::open() {
  auto detections = bus_.publisher(pubsub::topics::kDetections);
  auto done = bus_.publisher(pubsub::topics::kFrameDone);
  if (!detections.is_ok()) return detections.status();
  if (!done.is_ok()) return done.status();
  detections_writer_.emplace(std::move(detections).value());
  done_writer_.emplace(std::move(done).value());
  for (uint32_t agent : options_.partners) {
    if (request_writer(agent) == nullptr) return Status::transport("cannot open the request topic of agent " + std::to_string(agent));
  }
  auto dispatch = options_.dispatch;
  auto poses = bus_.subscribe(pubsub::topics::kAgentPose, [this, dispatch](const msg::AgentPose& p, const pubsub::SampleInfo& info) {
    if (written_by(p.agent_id(), info, "pose")) dispatch([this, p] { on_pose(p); });
  });
  auto responses = bus_.subscribe(pubsub::topics::feature_response_for(options_.ego_id),
                                  [this, dispatch](const msg::FeatureResponse& r, const pubsub::SampleInfo& info) {
                                    const int64_t arrived = options_.clock_ns();  // t3, before any queueing
                                    if (written_by(r.agent_id(), info, "response")) dispatch([this, r, arrived] { on_response(r, arrived); });
                                  });
  for (auto* sub : {&poses, &responses}) {
    if (!sub->is_ok()) return sub->status();
    subscriptions_.push_back(std::move(*sub).value());
  }
  return Status::ok();
}

void EgoNode::declare_paths(pubsub::FramePathReport& report) const {
  const pubsub::Subscription& poses = subscriptions_.at(0);
  const pubsub::Subscription& responses = subscriptions_.at(1);
  for (uint32_t agent : options_.mode == config::MODE_SINGLE ? std::vector<uint32_t>{} : options_.partners) {
    const std::string peer = pubsub::agent_node_name(agent);
    report.reads(pubsub::topics::kAgentPose.name, peer, pubsub::writers_of(poses));
    report.reads(pubsub::topics::feature_response_for(options_.ego_id).name, peer, pubsub::writers_of(responses));
    report.writes(pubsub::topics::query_request_for(agent).name, peer, pubsub::readers_of(*request_writers_.at(agent)));
  }
  report.writes(pubsub::topics::kFrameDone.name, pubsub::kWorldNodeName, pubsub::readers_of(*done_writer_));
}

bool EgoNode::written_by(uint32_t agent, const pubsub::SampleInfo& info, const char* what) {
  if (info.source == pubsub::agent_node_name(agent)) return true;
  const uint64_t forged = ++counters_.forged_samples;
  if (forged <= 10 || forged % 1000 == 0) {
    spdlog::warn("ego: a {} naming agent {} was written by '{}'; dropped ({} so far)", what, agent, info.source, forged);
  }
  return false;
}

void EgoNode::guard(const char* what, const std::function<void()>& handler) {
  const uint64_t before = counters_.handler_exceptions;
  guarded(what, counters_.handler_exceptions, handler);
  if (counters_.handler_exceptions != before) frame_.reset();  // a frame left half-done is not finished
}

pubsub::Publisher<msg::QueryRequest>* EgoNode::request_writer(uint32_t agent) {
  auto& writer = request_writers_[agent];
  if (!writer) {
    auto opened = bus_.publisher(pubsub::topics::query_request_for(agent));
    if (!opened.is_ok()) return nullptr;
    writer = std::make_unique<pubsub::Publisher<msg::QueryRequest>>(std::move(opened).value());
    // A request nobody waits for after the frame deadline expires with it (docs/WIRE.md, "No stale traffic").
    const auto lifespan = std::chrono::milliseconds(static_cast<int64_t>(std::ceil(std::max(0.0, options_.frame_deadline_ms))));
    if (Status s = writer->set_lifespan(lifespan); !s.is_ok()) spdlog::warn("ego: requests to agent {} keep no lifespan: {}", agent, s.message());
  }
  return writer.get();
}

void EgoNode::on_frame(const vehicle::FrameTick& tick) {
  guard("frame", [&] { start_frame(tick); });
}

void EgoNode::start_frame(const vehicle::FrameTick& tick) {
  if (frame_) {
    spdlog::warn("ego: frame {} still open when frame {} arrived; finishing it", frame_->tick.frame_id, tick.frame_id);
    finish();
  }
  if (poses_.advance_to(tick.frame_id)) {
    ++counters_.world_restarts;
    spdlog::info("ego: frame ids went back to {}: partner poses of the earlier run dropped", tick.frame_id);
  }
  const int64_t started = now();  // frame latency includes the ego's own sensing
  auto own = sensors_->capture(tick);
  if (!own.is_ok()) {
    ++counters_.capture_failures;
    spdlog::error("ego: no own features for frame {}: {}", tick.frame_id, own.status().message());
    return;
  }
  auto frame = std::make_unique<FrameState>();
  frame->started_ns = started;
  frame->own_sensing_ms = ms_between(started, now());
  frame->tick = tick;
  frame->world_T_ego = own->world_T_vehicle;
  frame->own = std::move(own).value();
  if (tick.last_frame) saw_last_frame_ = true;
  frame_ = std::move(frame);
  advance();
}

void EgoNode::on_pose(const msg::AgentPose& pose) {
  guard("pose", [&] {
    if (pose.agent_id() == options_.ego_id) return;
    const features::FeatureModel* model = model_of(pose);
    if (model == nullptr) {
      ++counters_.pose_rejections[config::name_of(config::POSE_FEATURE_MODEL_MISMATCH)];
      if (warned_models_.size() < 256 && warned_models_.insert({pose.agent_id(), pose.feature_model_digest()}).second) {
        spdlog::warn("ego: poses of agent {} refused: they advertise feature model '{}' ({:016x}), which this ego cannot decode",
                     pose.agent_id(), pose.feature_model().substr(0, features::kMaxModelName), pose.feature_model_digest());
      }
      return;
    }
    Status s = validate_pose(pose, *model);
    auto added = s.is_ok() ? poses_.add(pose) : Result<PoseTable::Added>(s);
    if (!added.is_ok()) {
      ++counters_.pose_rejections[config::name_of(config::POSE_BAD)];
      spdlog::warn("ego: pose of agent {} for frame {} rejected: {}", pose.agent_id(), pose.frame_id(), added.status().message());
      return;
    }
    if (*added == PoseTable::Added::kHeldAside) {
      ++counters_.pose_rejections[config::name_of(config::POSE_OUT_OF_WINDOW)];
      spdlog::warn("ego: pose of agent {} for frame {} is far from the ego's frame {}; held aside", pose.agent_id(), pose.frame_id(),
                   poses_.current().value_or(0));
      return;
    }
    if (frame_ && frame_->stage == FrameState::Stage::kWaitPoses) advance();
  });
}

void EgoNode::tick() {
  guard("tick", [&] {
    if (frame_) advance();
  });
}

void EgoNode::advance() {
  FrameState& f = *frame_;
  if (f.stage == FrameState::Stage::kWaitPoses) {
    std::size_t missing_present = 0, missing_absent = 0;
    if (options_.mode != config::MODE_SINGLE) {
      for (uint32_t agent : options_.partners) {
        if (poses_.find(agent, f.tick.frame_id) != nullptr) continue;
        ++(frames_without_pose_[agent] >= options_.absent_after_frames ? missing_absent : missing_present);
      }
    }
    const double waited_ms = ms_between(f.started_ns, now());
    const bool go = (missing_present == 0 &&
                     (missing_absent == 0 || waited_ms >= options_.absent_wait_fraction * options_.pose_deadline_ms)) ||
                    waited_ms >= options_.pose_deadline_ms;
    if (!go) return;
    select_and_request();
  }
  bool all_done = true;
  for (auto& [agent, pending] : f.pending) {
    if (f.outcome.count(agent)) continue;
    all_done = false;
    maybe_reask(agent, f);
  }
  if (all_done || now() >= answers_deadline_ns(f)) finish();
}

std::unique_ptr<Selector> EgoNode::make_selector(FrameState& f) const {
  if (options_.mode != config::MODE_ACTIVE) return nullptr;
  if (selector_.head) {
    PsaFusion own(options_.grid, options_.fusion);
    for (const CameraSamples& s : f.own_samples) own.add(s);
    return std::make_unique<MlpSelector>(*selector_.head, selector_.eps, query_terms_->terms(own.fuse()));
  }
  return std::make_unique<GeometricPrior>(options_.grid, ego_sees_well(options_.grid, f.own, options_.reliable_range_m, kPriorOcclusionMarginM));
}

void EgoNode::select_and_request() {
  FrameState& f = *frame_;
  const geometry::BevGridSpec& grid = options_.grid;
  const int64_t t0 = now();
  f.selection_started_ns = t0;
  f.pose_wait_ms = ms_between(f.started_ns, t0) - f.own_sensing_ms;
  for (const vehicle::CameraFeatures& cam : f.own.cameras) {
    PartnerCamera pc{0, options_.ego_id, cam.camera_id, cam.camera, f.world_T_ego};
    CameraSelection sel = score_camera(grid, pc, f.world_T_ego, nullptr, options_.detection.own);
    apply_threshold(sel, 0);
    f.own_selections.push_back(std::move(sel));
  }
  f.own_samples = own_samples(grid, f, options_.model);
  const std::unique_ptr<Selector> selector = make_selector(f);
  // Score every camera of every partner that sent its pose.
  int car = 1;
  for (uint32_t agent : options_.partners) {
    if (options_.mode == config::MODE_SINGLE) break;
    const msg::AgentPose* pose = poses_.find(agent, f.tick.frame_id);
    if (pose == nullptr) {
      f.outcome[agent] = {config::OUTCOME_NO_POSE, {}};
      ++frames_without_pose_[agent];
      continue;
    }
    frames_without_pose_[agent] = 0;
    if (const auto refused = age_gate_.check(agent, f.tick.stamp_ns, pose->capture_stamp_ns(), clocks_)) {
      f.outcome[agent] = {*refused, {}};
      continue;
    }
    f.poses[agent] = *pose;
    for (const msg::CameraInfo& info : pose->cameras()) {
      PartnerCamera pc{car, agent, info.camera_id(), protocol::camera_of(info), protocol::from_msg(pose->world_T_vehicle())};
      f.selections.push_back(score_camera(grid, pc, f.world_T_ego, selector.get(), options_.detection.own));
    }
    ++car;
  }
  if (selector) keep_best_per_cell(f.selections, selector_.max_partner_cameras_per_cell, grid.num_cells());
  for (CameraSelection& sel : f.selections) apply_threshold(sel, selector ? selector_.eps : 0);
  if (selector) apply_budgets(f);
  for (const auto& [agent, pose] : f.poses) send_request(agent, f);
  f.stage = FrameState::Stage::kWaitResponses;
  f.requests_ns = now();
  f.selection_ms = ms_between(t0, f.requests_ns);
}

void EgoNode::apply_budgets(FrameState& f) {
  const bool receive_budget = options_.receive_budget_bytes > 0;
  const std::size_t bytes_per_value = codec::bytes_per_value(options_.codec);
  WireChannelsByAgent channels;  // only of the partners some budget applies to
  for (const auto& [agent, pose] : f.poses) {
    const std::size_t budget = budget_.budget_for(agent);
    if (budget == 0 && !receive_budget) continue;
    channels[agent] = wire_channels(pose, options_.codec, model_of(pose)->projection_rank());
    if (budget == 0) continue;
    keep_within_budget(f.selections, agent, budget, options_.grid.n_ref, channels[agent], bytes_per_value);
    f.budget_bytes[agent] = budget;
  }
  if (receive_budget) keep_within_receive_budget(f.selections, options_.receive_budget_bytes, options_.grid.n_ref, channels, bytes_per_value);
}

void EgoNode::send_request(uint32_t agent, FrameState& f) {
  PendingRequest pending;
  pending.whole_maps = options_.mode == config::MODE_FEATURE_MAP;
  pending.full_weight = pending.whole_maps || selector_.head.has_value();
  std::map<uint32_t, std::vector<uint32_t>> cells;
  for (std::size_t i = 0; i < f.selections.size(); ++i) {
    const CameraSelection& sel = f.selections[i];
    if (sel.camera.agent_id != agent || sel.kept_cells.empty()) continue;
    cells[sel.camera.camera_id] = sel.kept_cells;
    pending.selection_of_camera[sel.camera.camera_id] = i;
  }
  if (cells.empty()) {
    f.outcome[agent] = {config::OUTCOME_NOT_ASKED, {}};
    return;
  }
  if (pending.whole_maps) {
    for (const msg::CameraInfo& info : f.poses.at(agent).cameras()) pending.answer.wanted.insert(info.camera_id());
  } else {
    for (const auto& [camera, kept] : cells) pending.answer.wanted.insert(camera);
  }
  const bool whole_maps = pending.whole_maps;
  f.pending[agent] = std::move(pending);
  write_ask(agent, f, whole_maps ? decltype(cells){} : cells, 0, options_.frame_deadline_ms);
}

int64_t EgoNode::answers_deadline_ns(const FrameState& f) const {
  return f.requests_ns + static_cast<int64_t>(options_.frame_deadline_ms * 1e6);
}

void EgoNode::write_ask(uint32_t agent, FrameState& f, const std::map<uint32_t, std::vector<uint32_t>>& cells, uint32_t attempt,
                        double answer_within_ms) {
  PendingRequest& pending = f.pending.at(agent);
  protocol::RequestHeader h;
  h.ego_id = options_.ego_id;
  h.target_agent_id = agent;
  h.frame_id = f.tick.frame_id;
  h.request_id = next_request_id_++;
  h.world_T_ego = f.world_T_ego;
  h.codec = options_.codec;
  h.whole_maps = pending.whole_maps;
  h.answer_within_ms = static_cast<uint32_t>(std::ceil(std::clamp(answer_within_ms, 0.0, 3.6e6)));
  h.attempt = attempt;
  msg::QueryRequest request = protocol::make_query_request(h, options_.grid, cells);
  Ask ask;
  ask.request_id = h.request_id;
  ask.attempt = attempt;
  if (cells.empty()) {  // whole maps of every camera: the parts follow the pose's camera order
    for (const msg::CameraInfo& info : f.poses.at(agent).cameras()) ask.cameras.push_back(info.camera_id());
  } else {
    for (const auto& [camera, kept] : cells) ask.cameras.push_back(camera);  // ascending, as the request's masks
  }
  ask.sent_ns = now();
  pending.answer.asks.push_back(std::move(ask));
  request.sent_stamp_ns(options_.clock_ns());  // t0: as late as the write allows
  clocks_.sent(agent, request.request_id(), request.sent_stamp_ns());
  if (Status s = request_writer(agent)->write(request); !s.is_ok()) {
    if (attempt == 0) f.outcome[agent] = {config::OUTCOME_SEND_FAILED, {}};
    else pending.answer.reasks_stopped = true;
    spdlog::warn("ego: request {} (attempt {}) to agent {}: {}", h.request_id, attempt, agent, s.message());
  }
}

void EgoNode::on_response(const msg::FeatureResponse& response, int64_t arrived_ns) {
  guard("response", [&] { accept_response(response, arrived_ns); });
}

void EgoNode::finish() {
  FrameState& f = *frame_;
  if (f.stage == FrameState::Stage::kWaitPoses) select_and_request();
  settle_answers(f);
  f.clocks = clocks_.estimates();
  const int64_t t_fuse = now();
  PsaFusion fusion(options_.grid, options_.fusion);
  for (const CameraSamples& s : f.own_samples) fusion.add(s);
  for (CameraSamples& s : f.samples) fusion.add(std::move(s));
  const std::vector<FusedCell> fused = fusion.fuse();
  const int64_t t_fused = now();
  const std::vector<BevBox> boxes = detect(options_.grid, fused, options_.detection);
  const int64_t t_head = now();
  const msg::Detections detections = detections_message(options_.ego_id, f.tick.frame_id, boxes);
  (void)detections_writer_->write(detections);

  RecordInputs in{options_.mode, selector_.kind, &options_.partners, options_.mode != config::MODE_SINGLE, &boxes,
                  bus_.meter().frame_counts(f.tick.frame_id), ms_between(t_fuse, t_fused), ms_between(t_fused, t_head),
                  ms_between(f.selection_started_ns, t_fused), ms_between(f.started_ns, t_head)};
  config::FrameRecord record = build_record(f, in);
  for (const config::PartnerOutcome& p : record.partners()) ++counters_.frame_outcomes[config::outcome_label(p)];
  const FrameResult result{options_.grid, detections, fused, f.selections, f};
  for (const auto& observer : options_.observers) observer->on_frame(result, record);
  last_record_ = std::move(record);
  ++counters_.frames;
  msg::FrameDone done;
  done.ego_id(options_.ego_id);
  done.frame_id(f.tick.frame_id);
  done.run_id(f.tick.run_id);
  (void)done_writer_->write(done);
  frame_.reset();
}

Status EgoNode::flush(std::chrono::milliseconds timeout) { return done_writer_->wait_for_acknowledgments(timeout); }

}  // namespace actformer::ego
