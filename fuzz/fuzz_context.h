#pragma once
// The fixed world of the fuzz targets and of the seed maker, so the seeds
// are real messages that the targets' entry points accept: a 50 x 50 grid,
// an ego and a partner (agent 1) with fake sensors (a ring of six 160 x 96
// cameras), frame 3, and the requests the ego would send agent 1 for it
// (sampled: every hit cell of every camera; whole maps).

#include "actformer/config/scenario.pb.h"
#include "common/features/feature_model.h"
#include "common/protocol/messages_io.h"
#include "ego/frame_state.h"
#include "ego/selection.h"
#include "tests/support/fake_vehicle.h"
#include "tests/support/wire_helpers.h"

namespace actformer::fuzz {

inline constexpr uint64_t kFrame = 3;
inline constexpr uint64_t kSampledRequestId = 1, kWholeMapRequestId = 2;

inline geometry::BevGridSpec grid() { return testing::grid_50(); }
// The scenario of the WorldState target: the intersection with small images.
inline config::Scenario world_scenario(config::Scenario intersection) {
  intersection.mutable_rig()->set_image_width(64);
  intersection.mutable_rig()->set_image_height(36);
  return intersection;
}

inline geometry::Mat4 ego_pose() { return testing::pose_at(3, 4, 0.2); }
inline geometry::Mat4 agent_pose() { return testing::pose_at(15, 4, 1.0); }

struct Context {
  features::FeatureModel model = *features::load_feature_model();
  msg::AgentPose pose;
  ego::FrameState frame;
  ego::PendingRequest sampled, whole;
  std::map<uint32_t, std::vector<uint32_t>> cells;  // the sampled request's cells by camera

  Context() {
    pose.agent_id(1);
    pose.frame_id(kFrame);
    pose.world_T_vehicle(protocol::to_msg(agent_pose()));
    std::vector<msg::CameraInfo> infos;
    const auto rig = testing::ring_rig(160, 96);
    for (std::size_t i = 0; i < rig.size(); ++i) {
      infos.push_back(protocol::camera_info(static_cast<uint32_t>(i), "CAM_" + std::to_string(i), rig[i], model.stride(),
                                            model.channels(), msg::CODEC_FP16));
    }
    pose.cameras(infos);
    frame.tick.frame_id = kFrame;
    frame.world_T_ego = ego_pose();
    frame.stage = ego::FrameState::Stage::kWaitResponses;
    frame.poses[1] = pose;
    for (std::size_t i = 0; i < rig.size(); ++i) {
      ego::PartnerCamera pc{1, 1, static_cast<uint32_t>(i), rig[i], agent_pose()};
      ego::CameraSelection sel = ego::score_camera(grid(), pc, ego_pose(), nullptr, ego::VehicleFootprint{});
      ego::apply_threshold(sel, 0);
      if (!sel.kept_cells.empty()) {
        sampled.selection_of_camera[static_cast<uint32_t>(i)] = frame.selections.size();
        cells[static_cast<uint32_t>(i)] = sel.kept_cells;
      }
      frame.selections.push_back(std::move(sel));
    }
    ego::Ask sampled_ask{kSampledRequestId, 0, {}, 0, false}, whole_ask{kWholeMapRequestId, 0, {}, 0, false};
    for (const auto& [camera, kept] : cells) {
      sampled_ask.cameras.push_back(camera);
      sampled.answer.wanted.insert(camera);
    }
    for (const msg::CameraInfo& info : pose.cameras()) {
      whole_ask.cameras.push_back(info.camera_id());
      whole.answer.wanted.insert(info.camera_id());
    }
    sampled.answer.asks.push_back(sampled_ask);
    whole.answer.asks.push_back(whole_ask);
    whole.whole_maps = true;
  }

  msg::QueryRequest request(bool whole_maps) const {
    protocol::RequestHeader h;
    h.ego_id = 0;
    h.target_agent_id = 1;
    h.frame_id = kFrame;
    h.request_id = whole_maps ? kWholeMapRequestId : kSampledRequestId;
    h.world_T_ego = ego_pose();
    h.codec = msg::CODEC_FP16;
    h.whole_maps = whole_maps;
    return protocol::make_query_request(h, grid(), whole_maps ? decltype(cells){} : cells);
  }
};

}  // namespace actformer::fuzz
