#include "tests/hostile/hostile_messages.h"

#include <limits>

#include "common/codec/mask_codec.h"
#include "common/protocol/messages_io.h"
#include "tests/support/wire_helpers.h"

namespace actformer::testing {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

msg::BevSpec bev(uint32_t side, uint32_t n_ref = 4) {
  msg::BevSpec b;
  b.rows(side);
  b.cols(side);
  b.x_min(-51.2);
  b.x_max(51.2);
  b.y_min(-51.2);
  b.y_max(51.2);
  b.z_min(0);
  b.z_max(3);
  b.n_ref(n_ref);
  return b;
}

msg::CameraMask mask(uint32_t camera, msg::MaskEncoding encoding, std::vector<uint8_t> data) {
  msg::CameraMask m;
  m.camera_id(camera);
  m.encoding(encoding);
  m.data(std::move(data));
  return m;
}

}  // namespace

Named<msg::QueryRequest> hostile_requests(const msg::AgentPose& pose, const msg::Mat4& world_T_ego) {
  msg::QueryRequest base;
  base.ego_id(0);
  base.target_agent_id(1);
  base.frame_id(pose.frame_id());
  base.world_T_ego(world_T_ego);
  base.bev(bev(50));
  base.codec(msg::CODEC_FP16);
  Named<msg::QueryRequest> out;
  auto add = [&](const std::string& name, auto&& edit) {
    msg::QueryRequest r = base;
    r.request_id(1'000'000 + out.size());
    edit(r);
    out.emplace_back(name, std::move(r));
  };
  add("run_near_2^64", [](msg::QueryRequest& r) { r.cameras({mask(0, msg::MASK_RUN_LENGTH, varints({5, ~0ull - 2}))}); });
  add("run_wraps_backwards", [](msg::QueryRequest& r) { r.cameras({mask(0, msg::MASK_RUN_LENGTH, varints({10, 5, ~0ull - 7, 10, 2483}))}); });
  add("all_set_4096x4096", [](msg::QueryRequest& r) {
    r.bev(bev(4096, 8));
    r.cameras({mask(0, msg::MASK_RUN_LENGTH, varints({0, 4096ull * 4096}))});
  });
  add("unknown_codec", [](msg::QueryRequest& r) {
    r.codec(static_cast<msg::FeatureCodec>(42));
    r.cameras({mask(0, msg::MASK_RUN_LENGTH, varints({0, 2500}))});
  });
  add("unknown_mask_encoding", [](msg::QueryRequest& r) { r.cameras({mask(0, static_cast<msg::MaskEncoding>(9), {1, 2, 3})}); });
  add("bitset_padding_set", [](msg::QueryRequest& r) { r.cameras({mask(0, msg::MASK_BITSET, std::vector<uint8_t>(313, 0xff))}); });
  add("truncated_varint", [](msg::QueryRequest& r) { r.cameras({mask(0, msg::MASK_RUN_LENGTH, {0x80, 0x80})}); });
  add("n_ref_huge", [](msg::QueryRequest& r) { r.bev(bev(50, 1u << 30)); });
  add("grid_zero", [](msg::QueryRequest& r) { r.bev(bev(0)); });
  add("grid_nan", [](msg::QueryRequest& r) {
    msg::BevSpec b = bev(50);
    b.x_min(kNaN);
    r.bev(b);
  });
  add("non_finite_pose", [](msg::QueryRequest& r) {
    msg::Mat4 m = r.world_T_ego();
    m.m()[3] = kNaN;
    r.world_T_ego(m);
  });
  add("non_rigid_pose", [](msg::QueryRequest& r) {
    msg::Mat4 m = r.world_T_ego();
    m.m()[0] = 5;
    r.world_T_ego(m);
  });
  add("wrong_target", [](msg::QueryRequest& r) { r.target_agent_id(2); });
  add("unknown_camera", [](msg::QueryRequest& r) { r.cameras({mask(77, msg::MASK_RUN_LENGTH, varints({0, 2500}))}); });
  add("duplicate_camera", [](msg::QueryRequest& r) {
    r.cameras({mask(0, msg::MASK_RUN_LENGTH, varints({0, 2500})), mask(0, msg::MASK_RUN_LENGTH, varints({0, 2500}))});
  });
  add("never_announced_frame", [](msg::QueryRequest& r) { r.frame_id(1ull << 62); });
  for (uint32_t ego = 100; ego < 200; ++ego) {  // more egos than an agent serves
    add("stranger_ego_" + std::to_string(ego), [ego](msg::QueryRequest& r) {
      r.ego_id(ego);
      r.cameras({mask(0, msg::MASK_RUN_LENGTH, varints({1200, 10, 1290}))});
    });
  }
  return out;
}

Named<msg::FeatureResponse> hostile_responses(uint64_t frame) {
  msg::FeatureResponse base;
  base.agent_id(1);
  base.ego_id(0);
  base.frame_id(frame);
  base.status(msg::RESPONSE_OK);
  msg::CameraFeatures cam;
  cam.camera_id(0);
  cam.codec(msg::CODEC_FP16);
  cam.layout(msg::PAYLOAD_POINTS);
  cam.validity(std::vector<uint8_t>(40, 0xff));
  cam.payload(std::vector<uint8_t>(4096, 0x3c));
  Named<msg::FeatureResponse> out;
  auto add = [&](const std::string& name, auto&& edit) {
    msg::FeatureResponse r = base;
    r.request_id(7'000'000 + out.size());
    msg::CameraFeatures c = cam;
    edit(r, c);
    if (r.cameras().empty()) r.cameras({c});
    out.emplace_back(name, std::move(r));
  };
  add("codec_out_of_range", [](msg::FeatureResponse&, msg::CameraFeatures& c) { c.codec(static_cast<msg::FeatureCodec>(7)); });
  add("layout_out_of_range", [](msg::FeatureResponse&, msg::CameraFeatures& c) { c.layout(static_cast<msg::PayloadLayout>(9)); });
  add("status_out_of_range", [](msg::FeatureResponse& r, msg::CameraFeatures&) { r.status(static_cast<msg::ResponseStatus>(99)); });
  add("megabyte_payload", [](msg::FeatureResponse&, msg::CameraFeatures& c) { c.payload(std::vector<uint8_t>(1 << 20, 0xff)); });
  add("many_cameras", [](msg::FeatureResponse& r, msg::CameraFeatures& c) { r.cameras(std::vector<msg::CameraFeatures>(2000, c)); });
  add("int8_without_scales", [](msg::FeatureResponse&, msg::CameraFeatures& c) { c.codec(msg::CODEC_INT8); });
  add("absurd_clock_stamps", [](msg::FeatureResponse& r, msg::CameraFeatures&) {
    r.request_sent_stamp_ns(std::numeric_limits<int64_t>::min());
    r.request_received_stamp_ns(std::numeric_limits<int64_t>::max());
    r.sent_stamp_ns(-1);
  });
  return out;
}

Named<msg::AgentPose> hostile_poses(const msg::AgentPose& real) {
  Named<msg::AgentPose> out;
  for (uint64_t k = 0; k < 8; ++k) {
    msg::AgentPose p = real;
    p.frame_id((1ull << 62) + k);
    out.emplace_back("far_future_" + std::to_string(k), p);
  }
  msg::AgentPose p = real;
  msg::Mat4 m = p.world_T_vehicle();
  m.m()[7] = kNaN;
  p.world_T_vehicle(m);
  out.emplace_back("nan_pose", p);
  p = real;
  p.cameras(std::vector<msg::CameraInfo>(100, real.cameras()[0]));
  out.emplace_back("hundred_cameras", p);
  p = real;
  auto cams = p.cameras();
  cams[0].feature_codec(static_cast<msg::FeatureCodec>(5));
  p.cameras(cams);
  out.emplace_back("camera_codec_out_of_range", p);
  p = real;
  cams = p.cameras();
  cams[0].fx(-1);
  p.cameras(cams);
  out.emplace_back("negative_focal", p);
  for (uint32_t id = 1000; id < 1400; ++id) {  // more agents than the ego tracks
    p = real;
    p.agent_id(id);
    out.emplace_back("stranger_agent_" + std::to_string(id), p);
  }
  return out;
}

Named<msg::WorldState> hostile_world_states(const msg::WorldState& real) {
  Named<msg::WorldState> out;
  msg::WorldState s = real;
  s.scenario_digest(s.scenario_digest() ^ 1);
  out.emplace_back("other_scenario", s);
  s = real;
  auto actors = s.actors();
  actors[4].center()[0] = kNaN;
  s.actors(actors);
  out.emplace_back("nan_actor", s);
  s = real;
  actors = s.actors();
  actors[4].object_class(static_cast<msg::ObjectClass>(12));
  s.actors(actors);
  out.emplace_back("unknown_class", s);
  s = real;
  actors = s.actors();
  actors.resize(5000, actors.back());
  s.actors(actors);
  out.emplace_back("five_thousand_actors", s);
  s = real;
  s.actors({});
  out.emplace_back("no_actors", s);
  return out;
}

Named<std::vector<uint8_t>> raw_garbage(const std::vector<uint8_t>& real) {
  Named<std::vector<uint8_t>> out;
  out.emplace_back("truncated", std::vector<uint8_t>(real.begin(), real.begin() + static_cast<long>(real.size() / 2)));
  std::vector<uint8_t> b = real;
  // QueryRequest in CDR, after the 4-byte encapsulation: ego 0, target 4,
  // frame 8, request 16, world_T_ego 24..152, bev 152..212 (rows, cols, six
  // doubles from 160, n_ref), codec 212, whole_maps 216, cameras length 220.
  b[4 + 216] = 2;
  out.emplace_back("boolean_two", b);
  b = real;
  for (int i = 0; i < 4; ++i) b[4 + 220 + i] = 0xff;  // the cameras sequence length
  out.emplace_back("sequence_length_2^32", b);
  out.emplace_back("empty", std::vector<uint8_t>{});
  out.emplace_back("only_encapsulation", std::vector<uint8_t>{0, 1, 0, 0});
  return out;
}

}  // namespace actformer::testing
