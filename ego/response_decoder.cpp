#include "ego/response_decoder.h"

#include <algorithm>

#include "common/codec/feature_codec.h"
#include "common/protocol/messages_io.h"
#include "common/sampling/bilinear_sampler.h"
#include "common/sampling/pillar_samples.h"
#include "ego/camera_sampling.h"

namespace actformer::ego {
namespace {

Status reject(const std::string& reason) { return Status::invalid_argument(reason); }

constexpr int kSemantic = features::kSemanticChannels;

// The semantic vectors (kSemanticChannels each) of n wire vectors:
// basis^T v, basis being wire channels x kSemanticChannels.
std::vector<float> to_semantic(const Eigen::MatrixXf& basis, const std::vector<float>& wire, std::size_t n) {
  std::vector<float> semantic(n * kSemantic);
  const auto cols = static_cast<Eigen::Index>(n);
  Eigen::Map<Eigen::MatrixXf>(semantic.data(), kSemantic, cols) =
      basis.transpose() * Eigen::Map<const Eigen::MatrixXf>(wire.data(), basis.rows(), cols);
  return semantic;
}

// The basis of one wire vector in semantic channels: B for the served
// channels, P B for the projected codec's k (the reconstruction P^T y is
// never formed). Null: the model cannot decode the codec.
const Eigen::MatrixXf* semantic_basis(msg::FeatureCodec codec, const features::FeatureModel& model) {
  return codec == msg::CODEC_PROJECTED ? model.projected_basis.get() : model.basis.get();
}

const CameraSelection* selection_for(const FrameState& f, const PendingRequest& pending, uint32_t agent, uint32_t camera) {
  if (pending.whole_maps) {
    for (const CameraSelection& s : f.selections) {
      if (s.camera.agent_id == agent && s.camera.camera_id == camera) return &s;
    }
    return nullptr;
  }
  const auto it = pending.selection_of_camera.find(camera);
  return it == pending.selection_of_camera.end() ? nullptr : &f.selections[it->second];
}

// Semantic vectors of one camera's payload at the expected points. Bilinear
// sampling is linear, so support pixels and whole maps are turned into
// semantic channels first and sampled at 16 channels instead of C.
Result<std::vector<float>> semantic_features(const msg::CameraFeatures& cam, const PendingRequest& pending,
                                             const sampling::PillarSamples& expected, const sampling::FeatureGridShape& shape,
                                             const features::FeatureModel& model) {
  if (static_cast<uint32_t>(cam.codec()) > msg::CODEC_PROJECTED) return reject("unknown_codec");
  if (static_cast<uint32_t>(cam.layout()) > msg::PAYLOAD_FEATURE_MAP) return reject("unknown_layout");
  const Eigen::MatrixXf* basis = semantic_basis(cam.codec(), model);
  if (!basis) return reject("bad_payload: the partner's feature model has no projection");
  const int wire_channels = static_cast<int>(basis->rows());
  const bool map_layout = cam.layout() == msg::PAYLOAD_FEATURE_MAP;
  if (map_layout != pending.whole_maps) return reject("unexpected_layout");
  std::vector<float> semantic(expected.points.size() * kSemantic);
  if (map_layout) {
    const std::size_t pixels = std::size_t(shape.width) * shape.height;
    auto map = codec::decode_features(cam.codec(), cam.payload(), cam.scales(), pixels, wire_channels);
    if (!map.is_ok()) return reject("bad_payload: " + map.status().message());
    const std::vector<float> semantic_map = to_semantic(*basis, *map, pixels);
    sampling::FeatureMapView view{semantic_map.data(), kSemantic, shape.height, shape.width};
    auto sampler = sampling::BilinearSampler::create(view, shape.stride);
    if (!sampler.is_ok()) return reject("bad_payload: " + sampler.status().message());
    for (std::size_t i = 0; i < expected.points.size(); ++i) {
      sampler->sample(expected.points[i].x(), expected.points[i].y(), &semantic[i * kSemantic]);
    }
    return semantic;
  }
  if (cam.validity() != expected.validity) return reject("validity_mismatch");
  const bool points = cam.layout() == msg::PAYLOAD_POINTS;
  const sampling::SupportPixels support(expected.points, shape);
  const std::size_t n = points ? expected.points.size() : support.pixels().size();
  auto values = codec::decode_features(cam.codec(), cam.payload(), cam.scales(), n, wire_channels);
  if (!values.is_ok()) return reject("bad_payload: " + values.status().message());
  const std::vector<float> decoded = to_semantic(*basis, *values, n);
  if (points) return decoded;
  for (std::size_t i = 0; i < expected.points.size(); ++i) support.sample(i, decoded.data(), kSemantic, &semantic[i * kSemantic]);
  return semantic;
}

}  // namespace

Status check_part(const msg::FeatureResponse& part, const FrameState& f, const Ask& ask, const msg::AgentPose& pose, uint32_t ego_id) {
  if (part.frame_id() != f.tick.frame_id) return reject("frame_mismatch");
  if (part.ego_id() != ego_id) return reject("ego_mismatch");
  if (part.cameras().empty()) return reject("missing_camera");
  if (part.cameras().size() > 1) return reject("bad_part: " + std::to_string(part.cameras().size()) + " cameras in one part");
  const uint32_t camera = part.cameras()[0].camera_id();
  const bool in_pose = std::any_of(pose.cameras().begin(), pose.cameras().end(), [&](const msg::CameraInfo& i) { return i.camera_id() == camera; });
  const auto at = std::find(ask.cameras.begin(), ask.cameras.end(), camera);
  if (!in_pose || at == ask.cameras.end()) return reject("unexpected_camera");
  if (part.parts() != ask.cameras.size() || part.part() != static_cast<uint32_t>(at - ask.cameras.begin())) {
    return reject("bad_part: part " + std::to_string(part.part()) + " of " + std::to_string(part.parts()) + " carries camera " +
                  std::to_string(camera) + ", asked as part " + std::to_string(at - ask.cameras.begin()) + " of " +
                  std::to_string(ask.cameras.size()));
  }
  return Status::ok();
}

Result<CameraSamples> decode_camera(const msg::CameraFeatures& cam, const FrameState& f, const PendingRequest& pending,
                                    const msg::AgentPose& pose, const geometry::BevGridSpec& grid, const features::FeatureModel& model) {
  const auto info = std::find_if(pose.cameras().begin(), pose.cameras().end(),
                                 [&](const msg::CameraInfo& i) { return i.camera_id() == cam.camera_id(); });
  const CameraSelection* sel = info == pose.cameras().end() ? nullptr : selection_for(f, pending, pose.agent_id(), cam.camera_id());
  if (sel == nullptr) return reject("unexpected_camera");
  const geometry::PinholeCamera camera = protocol::camera_of(*info);
  const sampling::FeatureGridShape shape = sampling::feature_grid_for(camera.width, camera.height, static_cast<int>(info->feature_stride()));
  const std::vector<uint32_t>& cells = pending.whole_maps ? sel->hits.cells : sel->kept_cells;
  auto projector = geometry::CameraProjector::create(camera, protocol::from_msg(pose.world_T_vehicle()), f.world_T_ego);
  if (!projector.is_ok()) return reject("bad_camera");
  const sampling::PillarSamples expected = sampling::project_pillars(grid, *projector, cells);
  auto semantic = semantic_features(cam, pending, expected, shape, model);
  if (!semantic.is_ok()) return semantic.status();
  CameraSamples samples;
  samples.car = sel->camera.car;
  samples.ego_T_camera = geometry::inverse_rigid(projector->camera_T_ego());
  samples.cells = cells;
  samples.scores = pending.full_weight ? std::vector<float>(cells.size(), 1.f) : sel->kept_scores;
  samples.ref_valid = pending.whole_maps ? sel->hits.ref_valid : sel->kept_ref_valid;
  samples.semantic = std::move(semantic).value();
  to_camera_frame(model, camera, expected.points, samples);
  return samples;
}

Result<CameraSamples> decode_part(const msg::FeatureResponse& part, const FrameState& f, const PendingRequest& pending, const Ask& ask,
                                  const msg::AgentPose& pose, const geometry::BevGridSpec& grid, const features::FeatureModel& model,
                                  uint32_t ego_id) {
  if (Status s = check_part(part, f, ask, pose, ego_id); !s.is_ok()) return s;
  return decode_camera(part.cameras()[0], f, pending, pose, grid, model);
}

bool plausible_timing(const msg::AgentTiming& t) {
  for (const float ms : {t.render_ms(), t.backbone_ms(), t.pose_publish_ms(), t.queue_ms(), t.serve_ms()}) {
    if (!(ms >= 0.0f && ms <= 1e6f)) return false;  // also NaN
  }
  return true;
}

std::size_t camera_feature_bytes(const msg::CameraFeatures& cam) { return cam.payload().size() + cam.validity().size() + 4 * cam.scales().size(); }

}  // namespace actformer::ego
