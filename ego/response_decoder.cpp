#include "ego/response_decoder.h"

#include <algorithm>
#include <set>

#include "common/codec/feature_codec.h"
#include "common/codec/projection.h"
#include "common/protocol/messages_io.h"
#include "common/sampling/bilinear_sampler.h"
#include "common/sampling/pillar_samples.h"

namespace actformer::ego {
namespace {

Status reject(const std::string& reason) { return Status::invalid_argument(reason); }

// The semantic vectors (kSemanticChannels each) of served vectors: E^T f.
std::vector<float> to_semantic(const Eigen::MatrixXf& embedding, const std::vector<float>& served, std::size_t n) {
  std::vector<float> semantic(n * features::kSemanticChannels);
  Eigen::Map<Eigen::MatrixXf>(semantic.data(), features::kSemanticChannels, static_cast<Eigen::Index>(n)) =
      embedding.transpose() * Eigen::Map<const Eigen::MatrixXf>(served.data(), embedding.rows(), static_cast<Eigen::Index>(n));
  return semantic;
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

// n vectors of the payload, c channels each: decoded, and for the
// projected codec reconstructed from the model's k channels.
Result<std::vector<float>> vectors_of(const msg::CameraFeatures& cam, std::size_t n, int c, const Eigen::MatrixXf* projection) {
  if (cam.codec() != msg::CODEC_PROJECTED) return codec::decode_features(cam.codec(), cam.payload(), cam.scales(), n, c);
  if (!projection) return Status::invalid_argument("the partner's feature model has no projection");
  auto projected = codec::decode_features(cam.codec(), cam.payload(), cam.scales(), n, static_cast<int>(projection->rows()));
  if (!projected.is_ok()) return projected.status();
  return codec::reconstruct(*projection, *projected, n);
}

// Served features (points x c) of one camera's payload at the expected points.
Result<std::vector<float>> served_features(const msg::CameraFeatures& cam, const PendingRequest& pending,
                                           const sampling::PillarSamples& expected, const sampling::FeatureGridShape& shape,
                                           int c, const Eigen::MatrixXf* projection) {
  if (static_cast<uint32_t>(cam.codec()) > msg::CODEC_PROJECTED) return reject("unknown_codec");
  if (static_cast<uint32_t>(cam.layout()) > msg::PAYLOAD_FEATURE_MAP) return reject("unknown_layout");
  const bool map_layout = cam.layout() == msg::PAYLOAD_FEATURE_MAP;
  if (map_layout != pending.whole_maps) return reject("unexpected_layout");
  std::vector<float> served(expected.points.size() * c);
  if (map_layout) {
    auto map = vectors_of(cam, std::size_t(shape.width) * shape.height, c, projection);
    if (!map.is_ok()) return reject("bad_payload: " + map.status().message());
    sampling::FeatureMapView view{map->data(), c, shape.height, shape.width};
    auto sampler = sampling::BilinearSampler::create(view, shape.stride);
    if (!sampler.is_ok()) return reject("bad_payload: " + sampler.status().message());
    for (std::size_t i = 0; i < expected.points.size(); ++i) sampler->sample(expected.points[i].x(), expected.points[i].y(), &served[i * c]);
    return served;
  }
  if (cam.validity() != expected.validity) return reject("validity_mismatch");
  const bool points = cam.layout() == msg::PAYLOAD_POINTS;
  const sampling::SupportPixels support(expected.points, shape);
  const std::size_t n = points ? expected.points.size() : support.pixels().size();
  auto values = vectors_of(cam, n, c, projection);
  if (!values.is_ok()) return reject("bad_payload: " + values.status().message());
  if (points) return std::move(values).value();
  for (std::size_t i = 0; i < expected.points.size(); ++i) support.sample(i, values->data(), c, &served[i * c]);
  return served;
}

}  // namespace

Result<std::vector<CameraSamples>> decode_response(const msg::FeatureResponse& response, const FrameState& f,
                                                   const PendingRequest& pending, const msg::AgentPose& pose,
                                                   const geometry::BevGridSpec& grid, const features::FeatureModel& model,
                                                   uint32_t ego_id) {
  if (response.frame_id() != f.tick.frame_id) return reject("frame_mismatch");
  if (response.ego_id() != ego_id) return reject("ego_mismatch");
  const int c = model.channels();
  std::set<uint32_t> seen;
  std::vector<CameraSamples> accepted;
  for (const msg::CameraFeatures& cam : response.cameras()) {
    const auto info = std::find_if(pose.cameras().begin(), pose.cameras().end(),
                                   [&](const msg::CameraInfo& i) { return i.camera_id() == cam.camera_id(); });
    if (info == pose.cameras().end() || !seen.insert(cam.camera_id()).second) return reject("unexpected_camera");
    const CameraSelection* sel = selection_for(f, pending, response.agent_id(), cam.camera_id());
    if (sel == nullptr) return reject("unexpected_camera");
    const geometry::PinholeCamera camera = protocol::camera_of(*info);
    const sampling::FeatureGridShape shape = sampling::feature_grid_for(camera.width, camera.height, static_cast<int>(info->feature_stride()));
    const std::vector<uint32_t>& cells = pending.whole_maps ? sel->hits.cells : sel->kept_cells;
    auto projector = geometry::CameraProjector::create(camera, protocol::from_msg(pose.world_T_vehicle()), f.world_T_ego);
    if (!projector.is_ok()) return reject("bad_camera");
    const sampling::PillarSamples expected = sampling::project_pillars(grid, *projector, cells);
    auto served = served_features(cam, pending, expected, shape, c, model.projection.get());
    if (!served.is_ok()) return served.status();
    CameraSamples samples;
    samples.car = sel->camera.car;
    samples.ego_T_camera = geometry::inverse_rigid(projector->camera_T_ego());
    samples.cells = cells;
    samples.scores = pending.whole_maps ? std::vector<float>(cells.size(), 1.f) : sel->kept_scores;
    samples.ref_valid = pending.whole_maps ? sel->hits.ref_valid : sel->kept_ref_valid;
    samples.semantic = to_semantic(*model.embedding, *served, expected.points.size());
    accepted.push_back(std::move(samples));
  }
  const std::size_t wanted = pending.whole_maps ? pose.cameras().size() : pending.selection_of_camera.size();
  if (seen.size() != wanted) return reject("missing_camera");
  return accepted;
}

}  // namespace actformer::ego
