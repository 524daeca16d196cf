#include "agent/request_server.h"

#include <set>

#include <spdlog/spdlog.h>

#include "common/codec/feature_codec.h"
#include "common/codec/mask_codec.h"
#include "common/codec/projection.h"
#include "common/protocol/messages_io.h"
#include "common/sampling/bilinear_sampler.h"
#include "common/sampling/pillar_samples.h"

namespace actformer::agent {
namespace {

using vehicle::CameraFeatures;
using vehicle::FrameFeatures;
using vehicle::FrameRing;
using protocol::response_status_name;

msg::CameraFeatures encoded(const CameraFeatures& cam, msg::FeatureCodec codec, msg::PayloadLayout layout,
                            std::vector<uint8_t> validity, const std::vector<float>& map_vectors, std::size_t n) {
  std::vector<float> values;
  int channels = cam.served_channels();
  if (codec == msg::CODEC_PROJECTED) {  // checked by serve(): the camera has a projection
    values = codec::project(*cam.map_projection, map_vectors, n);  // straight from the map's channels, never through all C
    channels = static_cast<int>(cam.map_projection->rows());
  } else {
    values = cam.serve(map_vectors, n);
  }
  codec::EncodedFeatures enc = codec::encode_features(codec, values.data(), n, channels);
  msg::CameraFeatures out;
  out.camera_id(cam.camera_id);
  out.validity(std::move(validity));
  out.codec(codec);
  out.layout(layout);
  out.scales(std::move(enc.scales));
  out.payload(std::move(enc.payload));
  return out;
}

msg::CameraFeatures whole_map(const CameraFeatures& cam, msg::FeatureCodec codec) {
  const std::size_t n = static_cast<std::size_t>(cam.map.width) * cam.map.height;
  return encoded(cam, codec, msg::PAYLOAD_FEATURE_MAP, {}, cam.map.data, n);
}

// Samples for the requested cells: per point, or the support pixels if fewer.
msg::CameraFeatures sampled(const CameraFeatures& cam, const geometry::BevGridSpec& grid,
                            const geometry::CameraProjector& projector, const std::vector<uint32_t>& cells,
                            msg::FeatureCodec codec) {
  sampling::PillarSamples samples = sampling::project_pillars(grid, projector, cells);
  const sampling::SupportPixels support(samples.points, {cam.map.width, cam.map.height, cam.stride});
  const int c = cam.map.channels;
  std::vector<float> vectors;
  if (support.pixels().size() < samples.points.size()) {
    vectors.reserve(support.pixels().size() * c);
    for (uint32_t pixel : support.pixels()) {
      const float* src = cam.map.view().pixel(static_cast<int>(pixel % cam.map.width), static_cast<int>(pixel / cam.map.width));
      vectors.insert(vectors.end(), src, src + c);
    }
    return encoded(cam, codec, msg::PAYLOAD_SUPPORT_PIXELS, std::move(samples.validity), vectors, support.pixels().size());
  }
  auto sampler = sampling::BilinearSampler::create(cam.map.view(), cam.stride);
  vectors.resize(samples.points.size() * c);
  for (std::size_t i = 0; i < samples.points.size(); ++i) {
    sampler->sample(samples.points[i].x(), samples.points[i].y(), &vectors[i * c]);
  }
  return encoded(cam, codec, msg::PAYLOAD_POINTS, std::move(samples.validity), vectors, samples.points.size());
}

}  // namespace

msg::FeatureResponse RequestServer::error(const msg::QueryRequest& request, msg::ResponseStatus status,
                                          const std::string& reason) {
  ++counts_[status];
  spdlog::warn("agent {}: request {} from ego {} for frame {} rejected ({}): {}", agent_id_, request.request_id(),
               request.ego_id(), request.frame_id(), response_status_name(status), reason);
  msg::FeatureResponse response;
  response.request_id(request.request_id());
  response.agent_id(agent_id_);
  response.ego_id(request.ego_id());
  response.frame_id(request.frame_id());
  response.status(status);
  response.reason(reason);
  return response;
}

msg::FeatureResponse RequestServer::serve(const msg::QueryRequest& request, const FrameRing& ring) {
  if (request.target_agent_id() != agent_id_) {
    return error(request, msg::RESPONSE_WRONG_TARGET,
                 "addressed to agent " + std::to_string(request.target_agent_id()) + ", this is agent " +
                     std::to_string(agent_id_));
  }
  const geometry::Mat4 world_T_ego = protocol::from_msg(request.world_T_ego());
  if (!world_T_ego.allFinite()) return error(request, msg::RESPONSE_NON_FINITE_POSE, "world_T_ego is not finite");
  if (Status s = geometry::validate_rigid_transform(world_T_ego, "world_T_ego"); !s.is_ok()) {
    return error(request, msg::RESPONSE_BAD_REQUEST, s.message());
  }
  const geometry::BevGridSpec grid = protocol::from_msg(request.bev());
  if (Status s = grid.validate(); !s.is_ok()) return error(request, msg::RESPONSE_BAD_REQUEST, s.message());
  if (grid.num_cells() > limits_.max_cells || grid.n_ref > limits_.max_ref_points) {
    return error(request, msg::RESPONSE_OVER_LIMIT,
                 "grid of " + std::to_string(grid.num_cells()) + " cells x " + std::to_string(grid.n_ref) +
                     " points exceeds this agent's limit of " + std::to_string(limits_.max_cells) + " cells x " +
                     std::to_string(limits_.max_ref_points) + " points");
  }
  if (static_cast<uint32_t>(request.codec()) > msg::CODEC_PROJECTED) {
    return error(request, msg::RESPONSE_BAD_REQUEST, "unknown feature codec");
  }
  const std::shared_ptr<const FrameFeatures> frame = ring.find(request.frame_id());
  if (!frame) {
    const auto span = ring.span();
    return error(request, msg::RESPONSE_FRAME_EVICTED,
                 "frame " + std::to_string(request.frame_id()) + " is not held" +
                     (span ? " (holding " + std::to_string(span->first) + ".." + std::to_string(span->second) + ")" : ""));
  }
  if (request.codec() == msg::CODEC_PROJECTED) {
    for (const CameraFeatures& cam : frame->cameras) {
      if (!cam.map_projection || cam.map_projection->cols() != cam.map.channels) {
        return error(request, msg::RESPONSE_BAD_REQUEST, "projected codec asked, but this agent's feature model has no projection");
      }
    }
  }

  msg::FeatureResponse response;
  response.request_id(request.request_id());
  response.agent_id(agent_id_);
  response.ego_id(request.ego_id());
  response.frame_id(request.frame_id());
  response.status(msg::RESPONSE_OK);
  std::vector<msg::CameraFeatures> cameras;
  if (request.whole_maps() && request.cameras().empty()) {
    for (const CameraFeatures& cam : frame->cameras) cameras.push_back(whole_map(cam, request.codec()));
    response.cameras(std::move(cameras));
    ++counts_[msg::RESPONSE_OK];
    return response;
  }
  std::set<uint32_t> seen;
  for (const msg::CameraMask& mask : request.cameras()) {
    const auto cam = std::find_if(frame->cameras.begin(), frame->cameras.end(),
                                  [&](const CameraFeatures& c) { return c.camera_id == mask.camera_id(); });
    if (cam == frame->cameras.end()) {
      return error(request, msg::RESPONSE_UNKNOWN_CAMERA, "no camera " + std::to_string(mask.camera_id()));
    }
    if (!seen.insert(mask.camera_id()).second) {
      return error(request, msg::RESPONSE_BAD_REQUEST, "camera " + std::to_string(mask.camera_id()) + " requested twice");
    }
    if (request.whole_maps()) {  // a re-ask for some cameras' whole maps: their masks are ignored
      cameras.push_back(whole_map(*cam, request.codec()));
      continue;
    }
    auto cells = codec::decode_mask(mask.encoding(), mask.data(), static_cast<uint32_t>(grid.num_cells()));
    if (!cells.is_ok()) {
      return error(request, msg::RESPONSE_BAD_MASK, "camera " + std::to_string(mask.camera_id()) + ": " + cells.status().message());
    }
    auto projector = geometry::CameraProjector::create(cam->camera, frame->world_T_vehicle, world_T_ego);
    if (!projector.is_ok()) return error(request, msg::RESPONSE_BAD_REQUEST, projector.status().message());
    cameras.push_back(sampled(*cam, grid, *projector, *cells, request.codec()));
  }
  response.cameras(std::move(cameras));
  ++counts_[msg::RESPONSE_OK];
  return response;
}

}  // namespace actformer::agent
