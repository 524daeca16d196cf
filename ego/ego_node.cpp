#include "ego/ego_node.h"

#include <google/protobuf/util/delimited_message_util.h>
#include <spdlog/spdlog.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>

#include "agent/request_server.h"
#include "common/codec/feature_codec.h"
#include "common/config/scenario_loader.h"
#include "common/protocol/messages_io.h"
#include "common/sampling/bilinear_sampler.h"
#include "common/sampling/pillar_samples.h"
#include "ego/detection_head.h"
#include "ego/pictures.h"

namespace actformer::ego {

const char* mode_name(Mode mode) {
  switch (mode) {
    case Mode::kSingle: return "single";
    case Mode::kAllHit: return "all_hit";
    case Mode::kActive: return "active";
    case Mode::kFeatureMap: return "feature_map";
  }
  return "unknown";
}

Result<Mode> parse_mode(const std::string& name) {
  for (Mode m : {Mode::kSingle, Mode::kAllHit, Mode::kActive, Mode::kFeatureMap}) {
    if (name == mode_name(m)) return m;
  }
  return Status::invalid_argument("mode must be single, all_hit, active or feature_map, got '" + name + "'");
}

struct EgoNode::Frame {
  enum class Stage { kWaitPoses, kWaitResponses };
  struct Pending {
    uint64_t request_id = 0;
    std::map<uint32_t, std::size_t> selection_of_camera;  // camera id -> index into selections
    bool whole_maps = false;
    int64_t sent_ns = 0;
  };

  msg::WorldState state;
  std::vector<sim::ActorBox> actors;
  geometry::Mat4 world_T_ego;
  agent::FrameFeatures own;
  Stage stage = Stage::kWaitPoses;
  int64_t started_ns = 0, requests_ns = 0;
  double pose_wait_ms = 0, selection_ms = 0;
  std::map<uint32_t, msg::AgentPose> poses;
  std::vector<CameraSelection> own_selections, selections;
  std::map<uint32_t, Pending> pending;  // by agent
  std::map<uint32_t, std::string> outcome;
  std::map<uint32_t, double> latency_ms;
  std::vector<CameraSamples> samples;      // accepted partner samples
  std::vector<CameraSamples> own_samples;  // the ego's own cameras at every own hit
};

namespace {

int64_t steady_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double ms_between(int64_t a, int64_t b) { return (b - a) / 1e6; }

Status validate_pose(const msg::AgentPose& pose, const features::FeatureModel& model) {
  if (Status s = geometry::validate_rigid_transform(protocol::from_msg(pose.world_T_vehicle()), "world_T_vehicle"); !s.is_ok()) return s;
  if (pose.cameras().empty() || pose.cameras().size() > 16) return Status::invalid_argument("AgentPose must list 1 to 16 cameras");
  std::set<uint32_t> ids;
  for (const msg::CameraInfo& info : pose.cameras()) {
    if (!ids.insert(info.camera_id()).second) return Status::invalid_argument("duplicate camera id");
    if (Status s = protocol::camera_of(info).validate(); !s.is_ok()) return s;
    if (info.feature_dim() != static_cast<uint32_t>(model.channels()) || info.feature_stride() == 0 || info.feature_stride() > 64) {
      return Status::invalid_argument("camera " + std::to_string(info.camera_id()) + " feature layout does not match the model");
    }
  }
  return Status::ok();
}

// The semantic vectors (kSemanticChannels each) of served vectors: E^T f.
std::vector<float> to_semantic(const Eigen::MatrixXf& embedding, const std::vector<float>& served, std::size_t n) {
  std::vector<float> semantic(n * features::kSemanticChannels);
  Eigen::Map<Eigen::MatrixXf>(semantic.data(), features::kSemanticChannels, static_cast<Eigen::Index>(n)) =
      embedding.transpose() * Eigen::Map<const Eigen::MatrixXf>(served.data(), embedding.rows(), static_cast<Eigen::Index>(n));
  return semantic;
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

}  // namespace

EgoNode::EgoNode(pubsub::Bus& bus, EgoOptions options, std::unique_ptr<agent::Backbone> backbone, sim::Town town)
    : bus_(bus),
      options_(std::move(options)),
      digest_(config::scenario_digest(options_.scenario)),
      backbone_(std::move(backbone)),
      town_(std::move(town)),
      renderer_(town_),
      rig_(config::camera_rig_of(options_.scenario)),
      grid_(config::bev_grid_of(options_.scenario)) {
  if (!options_.now_ns) options_.now_ns = steady_now;
  if (!options_.dispatch) options_.dispatch = [](std::function<void()> f) { f(); };
  for (int k = 0; k < options_.scenario.connected().count(); ++k) {
    if (static_cast<uint32_t>(k) != options_.ego_id) partners_.push_back(static_cast<uint32_t>(k));
  }
}

EgoNode::~EgoNode() = default;

Result<std::unique_ptr<EgoNode>> EgoNode::create(pubsub::Bus& bus, EgoOptions options, std::unique_ptr<agent::Backbone> backbone) {
  if (!(options.eps > 0 && options.eps < 1)) return Status::invalid_argument("eps must be in (0, 1)");
  if (options.ego_id >= static_cast<uint32_t>(options.scenario.connected().count())) {
    return Status::invalid_argument("ego id is not a connected vehicle of the scenario");
  }
  if (!options.model.embedding) return Status::invalid_argument("the ego needs a feature model");
  if (options.mlp && options.mlp->query_dim() != options.model.channels()) {
    return Status::invalid_argument("selector weights: query_dim must equal the feature model's channels");
  }
  sim::Town town = sim::build_town(options.scenario.town(), options.scenario.seed());
  std::unique_ptr<EgoNode> node(new EgoNode(bus, std::move(options), std::move(backbone), std::move(town)));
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
  for (uint32_t agent : partners_) {
    if (request_writer(agent) == nullptr) return Status::transport("cannot open the request topic of agent " + std::to_string(agent));
  }
  auto dispatch = options_.dispatch;
  auto world = bus_.subscribe(pubsub::topics::kWorldState, [this, dispatch](const msg::WorldState& s, const pubsub::SampleInfo&) {
    dispatch([this, s] { on_world_state(s); });
  });
  auto poses = bus_.subscribe(pubsub::topics::kAgentPose, [this, dispatch](const msg::AgentPose& p, const pubsub::SampleInfo&) {
    dispatch([this, p] { on_pose(p); });
  });
  auto responses = bus_.subscribe(pubsub::topics::feature_response_for(options_.ego_id),
                                  [this, dispatch](const msg::FeatureResponse& r, const pubsub::SampleInfo&) {
                                    dispatch([this, r] { on_response(r); });
                                  });
  for (auto* sub : {&world, &poses, &responses}) {
    if (!sub->is_ok()) return sub->status();
    subscriptions_.push_back(std::move(*sub).value());
  }
  if (!options_.record_path.empty()) {
    records_.open(options_.record_path, std::ios::binary | std::ios::trunc);
    if (!records_) return Status::io(options_.record_path + ": cannot write records");
  }
  if (!options_.picture_dir.empty()) std::filesystem::create_directories(options_.picture_dir);
  return Status::ok();
}

pubsub::Publisher<msg::QueryRequest>* EgoNode::request_writer(uint32_t agent) {
  auto& writer = request_writers_[agent];
  if (!writer) {
    auto opened = bus_.publisher(pubsub::topics::query_request_for(agent));
    if (!opened.is_ok()) return nullptr;
    writer = std::make_unique<pubsub::Publisher<msg::QueryRequest>>(std::move(opened).value());
  }
  return writer.get();
}

void EgoNode::on_world_state(const msg::WorldState& state) {
  if (state.scenario_digest() != digest_ || state.actors().size() <= options_.ego_id) {
    spdlog::warn("ego: frame {} ignored: WorldState from another scenario", state.frame_id());
    return;
  }
  if (frame_) {
    spdlog::warn("ego: frame {} still open when frame {} arrived; finishing it", frame_->state.frame_id(), state.frame_id());
    finish();
  }
  auto frame = std::make_unique<Frame>();
  frame->started_ns = now();
  frame->state = state;
  for (const msg::Actor& a : state.actors()) frame->actors.push_back(sim::from_message(a));
  frame->world_T_ego = sim::vehicle_pose_of(frame->actors[options_.ego_id]);
  std::vector<sim::CameraBuffers> buffers;
  renderer_.render_rig(rig_, frame->world_T_ego, frame->actors, options_.ego_id, buffers);
  agent::BackboneInput input;
  input.agent_id = options_.ego_id;
  input.frame_id = state.frame_id();
  input.actors = &frame->actors;
  for (std::size_t i = 0; i < rig_.size(); ++i) {
    input.views.push_back({static_cast<uint32_t>(i), rig_[i], frame->world_T_ego * rig_[i].vehicle_T_camera, &buffers[i]});
  }
  auto own = backbone_->run(input);
  if (!own.is_ok()) {
    spdlog::error("ego: own backbone failed: {}", own.status().message());
    return;
  }
  frame->own.frame_id = state.frame_id();
  frame->own.world_T_vehicle = frame->world_T_ego;
  frame->own.cameras = std::move(own).value();
  if (state.last_frame()) saw_last_frame_ = true;
  frame_ = std::move(frame);
  advance();
}

void EgoNode::on_pose(const msg::AgentPose& pose) {
  if (pose.agent_id() == options_.ego_id) return;
  if (Status s = validate_pose(pose, options_.model); !s.is_ok()) {
    ++counters_.partner_outcomes["bad_pose"];
    spdlog::warn("ego: pose of agent {} for frame {} rejected: {}", pose.agent_id(), pose.frame_id(), s.message());
    return;
  }
  auto& history = poses_[pose.agent_id()];
  history[pose.frame_id()] = pose;
  while (history.size() > 8) history.erase(history.begin());
  if (frame_ && frame_->stage == Frame::Stage::kWaitPoses) advance();
}

void EgoNode::tick() {
  if (frame_) advance();
}

void EgoNode::advance() {
  Frame& f = *frame_;
  if (f.stage == Frame::Stage::kWaitPoses) {
    std::size_t have = 0;
    if (options_.mode != Mode::kSingle) {
      for (uint32_t agent : partners_) {
        const auto it = poses_.find(agent);
        have += it != poses_.end() && it->second.count(f.state.frame_id());
      }
    }
    const bool all = options_.mode == Mode::kSingle || have == partners_.size();
    if (!all && ms_between(f.started_ns, now()) < options_.pose_deadline_ms) return;
    select_and_request();
    if (!frame_) return;
  }
  bool all_done = true;
  for (const auto& [agent, pending] : f.pending) all_done &= f.outcome.count(agent) > 0;
  if (all_done || ms_between(f.requests_ns, now()) >= options_.frame_deadline_ms) finish();
}

void EgoNode::select_and_request() {
  Frame& f = *frame_;
  const int64_t t0 = now();
  f.pose_wait_ms = ms_between(f.started_ns, t0);
  for (const agent::CameraFeatures& cam : f.own.cameras) {
    PartnerCamera pc{0, options_.ego_id, cam.camera_id, cam.camera, f.world_T_ego};
    CameraSelection sel = score_camera(grid_, pc, f.world_T_ego, nullptr);
    apply_threshold(sel, 0);
    f.own_selections.push_back(std::move(sel));
  }
  f.own_samples = own_samples(f);
  std::unique_ptr<Selector> selector;
  if (options_.mode == Mode::kActive) {
    if (options_.mlp) {
      PsaFusion own(grid_);
      for (const CameraSamples& s : f.own_samples) own.add(s);
      selector = std::make_unique<MlpSelector>(*options_.mlp, query_features(grid_, own.fuse(), *options_.model.embedding), options_.eps);
    } else {
      selector = std::make_unique<GeometricPrior>(grid_, ego_sees_well(grid_, f.own, options_.reliable_range_m, 2.0));
    }
  }
  // Score every camera of every partner that sent its pose.
  int car = 1;
  for (uint32_t agent : partners_) {
    if (options_.mode == Mode::kSingle) break;
    const auto history = poses_.find(agent);
    if (history == poses_.end() || !history->second.count(f.state.frame_id())) {
      f.outcome[agent] = "no_pose";
      continue;
    }
    const msg::AgentPose& pose = history->second.at(f.state.frame_id());
    f.poses[agent] = pose;
    for (const msg::CameraInfo& info : pose.cameras()) {
      PartnerCamera pc{car, agent, info.camera_id(), protocol::camera_of(info), protocol::from_msg(pose.world_T_vehicle())};
      f.selections.push_back(score_camera(grid_, pc, f.world_T_ego, selector.get()));
    }
    ++car;
  }
  if (selector) keep_best_per_cell(f.selections, options_.max_partner_cameras_per_cell, grid_.num_cells());
  for (CameraSelection& sel : f.selections) apply_threshold(sel, selector ? options_.eps : 0);
  // One request per partner.
  for (const auto& [agent, pose] : f.poses) {
    Frame::Pending pending;
    pending.whole_maps = options_.mode == Mode::kFeatureMap;
    std::map<uint32_t, std::vector<uint32_t>> cells;
    for (std::size_t i = 0; i < f.selections.size(); ++i) {
      const CameraSelection& sel = f.selections[i];
      if (sel.camera.agent_id != agent || sel.kept_cells.empty()) continue;
      cells[sel.camera.camera_id] = sel.kept_cells;
      pending.selection_of_camera[sel.camera.camera_id] = i;
    }
    if (cells.empty()) {
      f.outcome[agent] = "not_asked";
      continue;
    }
    protocol::RequestHeader h;
    h.ego_id = options_.ego_id;
    h.target_agent_id = agent;
    h.frame_id = f.state.frame_id();
    h.request_id = next_request_id_++;
    h.world_T_ego = f.world_T_ego;
    h.codec = options_.codec;
    h.whole_maps = pending.whole_maps;
    pending.request_id = h.request_id;
    msg::QueryRequest request = protocol::make_query_request(h, grid_, pending.whole_maps ? decltype(cells){} : cells);
    pending.sent_ns = now();
    f.pending[agent] = std::move(pending);
    if (Status s = request_writer(agent)->write(request); !s.is_ok()) f.outcome[agent] = "send_failed";
  }
  f.stage = Frame::Stage::kWaitResponses;
  f.requests_ns = now();
  f.selection_ms = ms_between(t0, f.requests_ns);
}

void EgoNode::on_response(const msg::FeatureResponse& response) {
  if (!frame_ || frame_->stage != Frame::Stage::kWaitResponses) {
    ++counters_.stray_responses;
    return;
  }
  Frame& f = *frame_;
  const auto pending = f.pending.find(response.agent_id());
  if (pending == f.pending.end() || pending->second.request_id != response.request_id() || f.outcome.count(response.agent_id())) {
    ++counters_.stray_responses;
    return;
  }
  f.latency_ms[response.agent_id()] = ms_between(pending->second.sent_ns, now());
  if (response.status() != msg::RESPONSE_OK) {
    f.outcome[response.agent_id()] = std::string("error:") + agent::response_status_name(response.status());
  } else if (Status s = use_response(response); !s.is_ok()) {
    f.outcome[response.agent_id()] = "rejected:" + s.message();
    spdlog::warn("ego: response of agent {} for frame {} rejected: {}", response.agent_id(), response.frame_id(), s.message());
  } else {
    f.outcome[response.agent_id()] = "ok";
  }
  advance();
}

Status EgoNode::use_response(const msg::FeatureResponse& response) {
  Frame& f = *frame_;
  const Frame::Pending& pending = f.pending.at(response.agent_id());
  if (response.frame_id() != f.state.frame_id()) return Status::invalid_argument("frame_mismatch");
  if (response.ego_id() != options_.ego_id) return Status::invalid_argument("ego_mismatch");
  const msg::AgentPose& pose = f.poses.at(response.agent_id());
  const Eigen::MatrixXf& embedding = *options_.model.embedding;
  const int c = options_.model.channels();
  std::set<uint32_t> seen;
  std::vector<CameraSamples> accepted;
  for (const msg::CameraFeatures& cam : response.cameras()) {
    const auto info = std::find_if(pose.cameras().begin(), pose.cameras().end(),
                                   [&](const msg::CameraInfo& i) { return i.camera_id() == cam.camera_id(); });
    if (info == pose.cameras().end() || !seen.insert(cam.camera_id()).second) return Status::invalid_argument("unexpected_camera");
    const geometry::PinholeCamera camera = protocol::camera_of(*info);
    const sampling::FeatureGridShape shape =
        sampling::feature_grid_for(camera.width, camera.height, static_cast<int>(info->feature_stride()));
    // The cells to fuse: the kept cells of a sampled request, every hit for whole maps.
    const CameraSelection* sel = nullptr;
    if (pending.whole_maps) {
      for (const CameraSelection& s : f.selections) {
        if (s.camera.agent_id == response.agent_id() && s.camera.camera_id == cam.camera_id()) sel = &s;
      }
    } else if (const auto it = pending.selection_of_camera.find(cam.camera_id()); it != pending.selection_of_camera.end()) {
      sel = &f.selections[it->second];
    }
    if (sel == nullptr) return Status::invalid_argument("unexpected_camera");
    const std::vector<uint32_t>& cells = pending.whole_maps ? sel->hits.cells : sel->kept_cells;
    auto projector = geometry::CameraProjector::create(camera, protocol::from_msg(pose.world_T_vehicle()), f.world_T_ego);
    if (!projector.is_ok()) return Status::invalid_argument("bad_camera");
    const sampling::PillarSamples expected = sampling::project_pillars(grid_, *projector, cells);
    std::vector<float> served(expected.points.size() * c);
    if (cam.layout() == msg::PAYLOAD_FEATURE_MAP) {
      if (!pending.whole_maps) return Status::invalid_argument("unexpected_layout");
      auto map = codec::decode_features(cam.codec(), cam.payload(), cam.scales(), std::size_t(shape.width) * shape.height, c);
      if (!map.is_ok()) return Status::invalid_argument("bad_payload");
      sampling::FeatureMapView view{map->data(), c, shape.height, shape.width};
      auto sampler = sampling::BilinearSampler::create(view, shape.stride);
      for (std::size_t i = 0; i < expected.points.size(); ++i) sampler->sample(expected.points[i].x(), expected.points[i].y(), &served[i * c]);
    } else {
      if (pending.whole_maps) return Status::invalid_argument("unexpected_layout");
      if (cam.validity() != expected.validity) return Status::invalid_argument("validity_mismatch");
      const sampling::SupportPixels support(expected.points, shape);
      const bool points = cam.layout() == msg::PAYLOAD_POINTS;
      if (!points && cam.layout() != msg::PAYLOAD_SUPPORT_PIXELS) return Status::invalid_argument("unexpected_layout");
      const std::size_t n = points ? expected.points.size() : support.pixels().size();
      auto values = codec::decode_features(cam.codec(), cam.payload(), cam.scales(), n, c);
      if (!values.is_ok()) return Status::invalid_argument("bad_payload");
      if (points) {
        served = std::move(values).value();
      } else {
        for (std::size_t i = 0; i < expected.points.size(); ++i) support.sample(i, values->data(), c, &served[i * c]);
      }
    }
    CameraSamples samples;
    samples.car = sel->camera.car;
    samples.ego_T_camera = geometry::inverse_rigid(projector->camera_T_ego());
    samples.cells = cells;
    if (pending.whole_maps) {
      samples.scores.assign(cells.size(), 1.f);
      samples.ref_valid = sel->hits.ref_valid;
    } else {
      samples.scores = sel->kept_scores;
      samples.ref_valid = sel->kept_ref_valid;
    }
    samples.semantic = to_semantic(embedding, served, expected.points.size());
    accepted.push_back(std::move(samples));
  }
  if (!pending.whole_maps && seen.size() != pending.selection_of_camera.size()) return Status::invalid_argument("missing_camera");
  for (CameraSamples& s : accepted) f.samples.push_back(std::move(s));
  return Status::ok();
}

std::vector<CameraSamples> EgoNode::own_samples(const Frame& f) const {
  std::vector<CameraSamples> out;
  for (std::size_t i = 0; i < f.own_selections.size(); ++i) {
    const CameraSelection& sel = f.own_selections[i];
    const agent::CameraFeatures& cam = f.own.cameras[i];
    auto projector = geometry::CameraProjector::create(cam.camera, f.world_T_ego, f.world_T_ego);
    auto sampler = sampling::BilinearSampler::create(cam.map.view(), cam.stride);
    if (!projector.is_ok() || !sampler.is_ok() || sel.hits.cells.empty()) continue;
    const sampling::PillarSamples points = sampling::project_pillars(grid_, *projector, sel.hits.cells);
    CameraSamples samples{0, geometry::inverse_rigid(projector->camera_T_ego()), sel.hits.cells,
                          std::vector<float>(sel.hits.cells.size(), 1.f), sel.hits.ref_valid, {}};
    samples.semantic.resize(points.points.size() * features::kSemanticChannels);
    for (std::size_t p = 0; p < points.points.size(); ++p) {
      sampler->sample(points.points[p].x(), points.points[p].y(), &samples.semantic[p * features::kSemanticChannels]);
    }
    out.push_back(std::move(samples));
  }
  return out;
}

std::vector<GroundTruthBox> EgoNode::ground_truth(const Frame& f) const {
  // Visibility: some camera of some connected vehicle sees >= 3 pixels of the box at quarter resolution.
  std::set<uint32_t> visible;
  std::vector<geometry::PinholeCamera> small = rig_;
  for (geometry::PinholeCamera& cam : small) {
    cam.width = std::max(1, cam.width / 4);
    cam.height = std::max(1, cam.height / 4);
    cam.fx /= 4;
    cam.fy /= 4;
    cam.cx /= 4;
    cam.cy /= 4;
  }
  for (int k = 0; k < options_.scenario.connected().count(); ++k) {
    std::vector<sim::CameraBuffers> buffers;
    renderer_.render_rig(small, sim::vehicle_pose_of(f.actors[k]), f.actors, static_cast<uint32_t>(k), buffers);
    for (const sim::CameraBuffers& b : buffers) {
      std::map<int32_t, int> counts;
      for (int y = 0; y < b.instance.rows; ++y) {
        const int32_t* row = b.instance.ptr<int32_t>(y);
        for (int x = 0; x < b.instance.cols; ++x) ++counts[row[x]];
      }
      for (const auto& [id, n] : counts) {
        if (id > sim::kNoInstance && id < sim::kBuildingInstanceBase && n >= 3) visible.insert(static_cast<uint32_t>(id - 1));
      }
    }
  }
  const geometry::Mat4 ego_T_world = geometry::inverse_rigid(f.world_T_ego);
  const double ego_yaw = f.actors[options_.ego_id].yaw;
  std::vector<GroundTruthBox> truth;
  for (const sim::ActorBox& a : f.actors) {
    if (a.id == options_.ego_id) continue;
    const Eigen::Vector3d c = (ego_T_world * a.center.homogeneous()).head<3>();
    if (c.x() < grid_.x_min || c.x() > grid_.x_max || c.y() < grid_.y_min || c.y() > grid_.y_max) continue;
    GroundTruthBox g;
    g.box.object_class = static_cast<int>(a.actor_class);
    g.box.center = c.cast<float>();
    g.box.size = a.size.cast<float>();
    g.box.yaw = static_cast<float>(a.yaw - ego_yaw);
    g.visible = visible.count(a.id) > 0;
    truth.push_back(g);
  }
  return truth;
}

void EgoNode::finish() {
  Frame& f = *frame_;
  if (f.stage == Frame::Stage::kWaitPoses) select_and_request();
  for (const auto& [agent, pending] : f.pending) {
    if (!f.outcome.count(agent)) f.outcome[agent] = "timeout";
  }
  const int64_t t_fuse = now();
  PsaFusion fusion(grid_);
  for (const CameraSamples& s : f.own_samples) fusion.add(s);
  for (CameraSamples& s : f.samples) fusion.add(std::move(s));
  const std::vector<FusedCell> fused = fusion.fuse();
  const std::vector<BevBox> boxes = detect(grid_, fused);
  const double fusion_ms = ms_between(t_fuse, now());

  msg::Detections detections;
  detections.ego_id(options_.ego_id);
  detections.frame_id(f.state.frame_id());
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
  (void)detections_writer_->write(detections);

  const std::vector<GroundTruthBox> truth = ground_truth(f);
  evaluator_.add_frame(boxes, truth);

  config::FrameRecord record;
  record.set_mode(mode_name(options_.mode));
  record.set_n_cars(static_cast<uint32_t>(partners_.size() + 1));  // the scenario's cars, whatever the mode uses
  record.set_frame_id(f.state.frame_id());
  uint64_t own_pairs = 0, ori = 0, act = 0;
  for (const CameraSelection& s : f.own_selections) own_pairs += s.hits.cells.size();
  for (uint32_t agent : partners_) {
    if (options_.mode == Mode::kSingle) break;
    config::PartnerOutcome* p = record.add_partners();
    p->set_agent_id(agent);
    p->set_outcome(f.outcome.count(agent) ? f.outcome.at(agent) : "not_asked");
    p->set_request_to_response_ms(f.latency_ms.count(agent) ? f.latency_ms.at(agent) : -1.0);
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
    ++counters_.partner_outcomes[p->outcome()];
  }
  record.set_n_ori_partners(ori);
  record.set_n_act_partners(act);
  record.set_n_ori(own_pairs + ori);
  record.set_n_act(own_pairs + act);
  for (const auto& [key, count] : bus_.meter().frame_counts(f.state.frame_id())) {
    config::TopicBytes* b = record.add_bytes();
    b->set_topic(key.topic);
    b->set_peer(key.peer);
    b->set_outgoing(key.direction == accounting::Direction::kSent);
    b->set_samples(count.samples);
    b->set_payload_bytes(count.payload_bytes);
    b->set_overhead_bytes(count.overhead_bytes);
  }
  config::Latency* latency = record.mutable_latency();
  latency->set_pose_wait_ms(f.pose_wait_ms);
  latency->set_selection_ms(f.selection_ms);
  latency->set_fusion_ms(fusion_ms);
  latency->set_total_ms(ms_between(f.started_ns, now()));
  for (const BevBox& b : boxes) *record.add_detections() = to_record(b, true);
  for (const GroundTruthBox& g : truth) *record.add_ground_truth() = to_record(g.box, g.visible);
  if (records_.is_open()) {
    google::protobuf::util::SerializeDelimitedToOstream(record, &records_);
    records_.flush();
  }
  if (!options_.picture_dir.empty() && options_.picture_every > 0 && f.state.frame_id() % options_.picture_every == 0) {
    write_pictures(f, fused, boxes, truth);
  }
  last_record_ = std::move(record);
  ++counters_.frames;
  msg::FrameDone done;
  done.ego_id(options_.ego_id);
  done.frame_id(f.state.frame_id());
  (void)done_writer_->write(done);
  frame_.reset();
}

void EgoNode::write_pictures(const Frame& f, const std::vector<FusedCell>& fused, const std::vector<BevBox>& boxes,
                             const std::vector<GroundTruthBox>& truth) const {
  char prefix[64];
  std::snprintf(prefix, sizeof prefix, "/frame_%05llu", static_cast<unsigned long long>(f.state.frame_id()));
  const std::string base = options_.picture_dir + prefix;
  for (uint32_t agent : partners_) {
    std::vector<const CameraSelection*> cams;
    for (const CameraSelection& s : f.selections) {
      if (s.camera.agent_id == agent) cams.push_back(&s);
    }
    if (!cams.empty()) write_interest_map(base + "_interest_agent_" + std::to_string(agent) + ".png", grid_, cams);
  }
  write_fused_bev(base + "_bev.png", grid_, fused, boxes, truth);
}

}  // namespace actformer::ego
