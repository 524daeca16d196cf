#pragma once
// Conversions between geometry types and their wire messages, and the
// construction of a QueryRequest, shared by ego, agent and tests.

#include <map>
#include <vector>

#include "actformer/msg/agent_pose.h"
#include "actformer/msg/query.h"
#include "common/geometry/bev_grid.h"
#include "common/geometry/pinhole_camera.h"

namespace actformer::protocol {

msg::BevSpec to_msg(const geometry::BevGridSpec& grid);
geometry::BevGridSpec from_msg(const msg::BevSpec& spec);
msg::Mat4 to_msg(const geometry::Mat4& transform);
geometry::Mat4 from_msg(const msg::Mat4& transform);
// The pinhole camera of a CameraInfo (not validated), and the CameraInfo of a
// camera with its feature layout.
geometry::PinholeCamera camera_of(const msg::CameraInfo& info);
msg::CameraInfo camera_info(uint32_t camera_id, const std::string& name, const geometry::PinholeCamera& camera,
                            int feature_stride, int feature_dim, msg::FeatureCodec codec);

// A short name for a response status ("ok", "bad_mask", ...; "unknown" out of range).
const char* response_status_name(msg::ResponseStatus status);

struct RequestHeader {
  uint32_t ego_id = 0;
  uint32_t target_agent_id = 0;
  uint64_t frame_id = 0;
  uint64_t request_id = 0;
  geometry::Mat4 world_T_ego = geometry::Mat4::Identity();
  msg::FeatureCodec codec = msg::CODEC_FP16;
  bool whole_maps = false;
  uint32_t answer_within_ms = 0;  // 0: no limit
  uint32_t attempt = 0;           // 0: the first ask; k: the k-th re-ask of the frame
};

// One mask per camera (ascending cells each), each encoded as the smaller of
// bitset and run-length, in ascending camera id (the order the answer's
// parts follow). With whole_maps, listed cameras ask for those cameras'
// maps only (their cells are ignored; a re-ask lists them with none).
msg::QueryRequest make_query_request(const RequestHeader& header, const geometry::BevGridSpec& grid,
                                     const std::map<uint32_t, std::vector<uint32_t>>& cells_by_camera);

}  // namespace actformer::protocol
