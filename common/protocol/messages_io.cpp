#include "common/protocol/messages_io.h"

#include "common/codec/mask_codec.h"

namespace actformer::protocol {

msg::BevSpec to_msg(const geometry::BevGridSpec& g) {
  msg::BevSpec s;
  s.rows(static_cast<uint32_t>(g.rows));
  s.cols(static_cast<uint32_t>(g.cols));
  s.x_min(g.x_min);
  s.x_max(g.x_max);
  s.y_min(g.y_min);
  s.y_max(g.y_max);
  s.z_min(g.z_min);
  s.z_max(g.z_max);
  s.n_ref(static_cast<uint32_t>(g.n_ref));
  return s;
}

geometry::BevGridSpec from_msg(const msg::BevSpec& s) {
  geometry::BevGridSpec g;
  g.rows = static_cast<int>(std::min<uint32_t>(s.rows(), 1u << 20));
  g.cols = static_cast<int>(std::min<uint32_t>(s.cols(), 1u << 20));
  g.x_min = s.x_min();
  g.x_max = s.x_max();
  g.y_min = s.y_min();
  g.y_max = s.y_max();
  g.z_min = s.z_min();
  g.z_max = s.z_max();
  g.n_ref = static_cast<int>(std::min<uint32_t>(s.n_ref(), 1u << 20));
  return g;
}

msg::Mat4 to_msg(const geometry::Mat4& transform) {
  msg::Mat4 m;
  m.m(geometry::to_row_major(transform));
  return m;
}

geometry::Mat4 from_msg(const msg::Mat4& transform) { return geometry::from_row_major(transform.m()); }

geometry::PinholeCamera camera_of(const msg::CameraInfo& info) {
  geometry::PinholeCamera cam;
  cam.width = static_cast<int>(std::min<uint32_t>(info.width(), 1u << 16));
  cam.height = static_cast<int>(std::min<uint32_t>(info.height(), 1u << 16));
  cam.fx = info.fx();
  cam.fy = info.fy();
  cam.cx = info.cx();
  cam.cy = info.cy();
  cam.vehicle_T_camera = from_msg(info.vehicle_T_camera());
  return cam;
}

msg::CameraInfo camera_info(uint32_t camera_id, const std::string& name, const geometry::PinholeCamera& camera,
                            int feature_stride, int feature_dim, msg::FeatureCodec codec) {
  msg::CameraInfo info;
  info.camera_id(camera_id);
  info.name(name);
  info.width(static_cast<uint32_t>(camera.width));
  info.height(static_cast<uint32_t>(camera.height));
  info.fx(camera.fx);
  info.fy(camera.fy);
  info.cx(camera.cx);
  info.cy(camera.cy);
  info.vehicle_T_camera(to_msg(camera.vehicle_T_camera));
  info.feature_stride(static_cast<uint32_t>(feature_stride));
  info.feature_dim(static_cast<uint32_t>(feature_dim));
  info.feature_codec(codec);
  return info;
}

msg::QueryRequest make_query_request(const RequestHeader& h, const geometry::BevGridSpec& grid,
                                     const std::map<uint32_t, std::vector<uint32_t>>& cells_by_camera) {
  msg::QueryRequest request;
  request.ego_id(h.ego_id);
  request.target_agent_id(h.target_agent_id);
  request.frame_id(h.frame_id);
  request.request_id(h.request_id);
  request.world_T_ego(to_msg(h.world_T_ego));
  request.bev(to_msg(grid));
  request.codec(h.codec);
  request.whole_maps(h.whole_maps);
  request.answer_within_ms(h.answer_within_ms);
  request.attempt(h.attempt);
  std::vector<msg::CameraMask> masks;
  for (const auto& [camera, cells] : cells_by_camera) {
    codec::EncodedMask encoded = codec::encode_mask(cells, static_cast<uint32_t>(grid.num_cells()));
    msg::CameraMask mask;
    mask.camera_id(camera);
    mask.encoding(encoded.encoding);
    mask.data(std::move(encoded.data));
    masks.push_back(std::move(mask));
  }
  request.cameras(std::move(masks));
  return request;
}

const char* response_status_name(msg::ResponseStatus status) {
  switch (status) {
    case msg::RESPONSE_OK: return "ok";
    case msg::RESPONSE_UNKNOWN_CAMERA: return "unknown_camera";
    case msg::RESPONSE_BAD_MASK: return "bad_mask";
    case msg::RESPONSE_FRAME_EVICTED: return "frame_evicted";
    case msg::RESPONSE_NON_FINITE_POSE: return "non_finite_pose";
    case msg::RESPONSE_WRONG_TARGET: return "wrong_target";
    case msg::RESPONSE_BAD_REQUEST: return "bad_request";
    case msg::RESPONSE_OVER_LIMIT: return "over_limit";
  }
  return "unknown";
}

}  // namespace actformer::protocol
