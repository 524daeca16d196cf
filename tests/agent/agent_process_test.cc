// The agent process over real Fast DDS: it answers a hand-built request from
// a test client, and rejects a bad one with its reason.

#include <gtest/gtest.h>

#include <condition_variable>
#include <csignal>
#include <map>
#include <mutex>

#include "common/config/scenario_loader.h"
#include "common/geometry/hit_set.h"
#include "common/process/child_process.h"
#include "common/protocol/messages_io.h"
#include "common/pubsub/dds/dds_bus.h"
#include "common/config/vocabulary.h"
#include "common/vehicle/backbone_choice.h"
#include "common/pubsub/frame_path_report.h"
#include "common/pubsub/messages.h"
#include "common/sampling/pillar_samples.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/world/world.h"
#include "tests/support/inbox.h"

namespace actformer {
namespace {

using testing::Inbox;

TEST(AgentProcess, AnswersAHandBuiltRequestOverDds) {
  const int domain = 61;
  pubsub::TransportConfig transport;
  transport.domain_id = domain;
  auto bus = pubsub::DdsBus::create("ego_0", transport);
  ASSERT_TRUE(bus.is_ok());
  Inbox<msg::AgentPose> poses;
  Inbox<msg::WorldState> states;
  Inbox<msg::FeatureResponse> responses;
  auto pose_sub = (*bus)->subscribe(pubsub::topics::kAgentPose, [&](const msg::AgentPose& p, const pubsub::SampleInfo&) { poses.put(p.frame_id(), p); });
  auto world_sub = (*bus)->subscribe(pubsub::topics::kWorldState, [&](const msg::WorldState& s, const pubsub::SampleInfo&) { states.put(s.frame_id(), s); });
  auto response_sub = (*bus)->subscribe(pubsub::topics::feature_response_for(0),
                                        [&](const msg::FeatureResponse& r, const pubsub::SampleInfo&) { responses.put(r.request_id(), r); });
  auto requests = (*bus)->publisher(pubsub::topics::query_request_for(1));
  ASSERT_TRUE(pose_sub.is_ok() && world_sub.is_ok() && response_sub.is_ok() && requests.is_ok());
  // What an ego reports before the world starts (NodeReady): its paths to the agent and the world.
  auto paths = pubsub::FramePathReport::create(**bus);
  ASSERT_TRUE(paths.is_ok());
  (*paths)->reads(pubsub::topics::kAgentPose.name, "agent_1", pubsub::writers_of(*pose_sub));
  (*paths)->reads(pubsub::topics::feature_response_for(0).name, "agent_1", pubsub::writers_of(*response_sub));
  (*paths)->writes(pubsub::topics::query_request_for(1).name, "agent_1", pubsub::readers_of(*requests));
  (*paths)->reads(pubsub::topics::kWorldState.name, pubsub::kWorldNodeName, pubsub::writers_of(*world_sub));
  (*paths)->start();

  const std::string dir = ::testing::TempDir();
  auto agent = process::ChildProcess::spawn({ACTFORMER_AGENT, "--id", "1", "--domain", std::to_string(domain)}, dir + "/agent_1.log");
  auto world = process::ChildProcess::spawn({ACTFORMER_WORLD, "--frames", "60", "--rate", "5", "--domain", std::to_string(domain),
                                             "--wait-for", "agent_1,ego_0"},
                                            dir + "/agent_test_world.log");
  ASSERT_TRUE(agent.is_ok() && world.is_ok());

  auto pose = poses.wait_any(std::chrono::seconds(30));
  ASSERT_TRUE(pose.has_value()) << "no AgentPose; see " << dir << "/agent_1.log";
  auto state = states.wait_for(pose->frame_id(), std::chrono::seconds(10));
  ASSERT_TRUE(state.has_value());
  EXPECT_EQ(pose->cameras().size(), 6u);
  EXPECT_EQ(pose->cameras()[0].feature_dim(), static_cast<uint32_t>(vehicle::feature_model_for(config::kDefaultBackbone, "")->channels()));

  // Ask for every cell of the ego's grid that agent camera 0 sees.
  auto scenario = sim::load_scenario("intersection");
  const geometry::BevGridSpec grid = config::bev_grid_of(*scenario);
  const geometry::Mat4 world_T_ego = sim::vehicle_pose_of(sim::from_message(state->actors()[0]));
  uint32_t camera = 0;
  std::vector<uint32_t> cells;
  for (; camera < 6 && cells.empty(); ++camera) {
    auto projector = geometry::CameraProjector::create(protocol::camera_of(pose->cameras()[camera]),
                                                       protocol::from_msg(pose->world_T_vehicle()), world_T_ego);
    cells = geometry::compute_camera_hits(grid, *projector)->cells;
  }
  --camera;
  ASSERT_FALSE(cells.empty());
  protocol::RequestHeader h;
  h.target_agent_id = 1;
  h.frame_id = pose->frame_id();
  h.request_id = 7;
  h.world_T_ego = world_T_ego;
  ASSERT_TRUE(requests->write(protocol::make_query_request(h, grid, {{camera, cells}})).is_ok());
  auto response = responses.wait_for(7, std::chrono::seconds(10));
  ASSERT_TRUE(response.has_value()) << "no response; see " << dir << "/agent_1.log";
  EXPECT_EQ(response->status(), msg::RESPONSE_OK) << response->reason();
  ASSERT_EQ(response->cameras().size(), 1u);
  const msg::CameraFeatures& got = response->cameras()[0];
  auto valid = sampling::count_valid(got.validity(), cells.size() * grid.n_ref);
  ASSERT_TRUE(valid.is_ok());
  EXPECT_GT(*valid, 0u);
  const std::size_t channels = static_cast<std::size_t>(vehicle::feature_model_for(config::kDefaultBackbone, "")->channels());
  EXPECT_EQ(got.payload().size() % (channels * 2), 0u) << "fp16 vectors of the default model's channels";

  h.request_id = 8;
  ASSERT_TRUE(requests->write(protocol::make_query_request(h, grid, {{17, cells}})).is_ok());
  auto rejected = responses.wait_for(8, std::chrono::seconds(10));
  ASSERT_TRUE(rejected.has_value());
  EXPECT_EQ(rejected->status(), msg::RESPONSE_UNKNOWN_CAMERA);

  world->signal(SIGTERM);
  agent->signal(SIGTERM);
  EXPECT_EQ(world->wait_for(std::chrono::seconds(10)), 0);
  EXPECT_EQ(agent->wait_for(std::chrono::seconds(10)), 0);
}

}  // namespace
}  // namespace actformer

namespace actformer {
namespace {

TEST(AgentProcess, ExitsWhenNoWorldEverAppears) {
  // Once: an agent without a world waited forever.
  auto agent = process::ChildProcess::spawn({ACTFORMER_AGENT, "--id", "1", "--domain", "67", "--no-world-exit", "1"},
                                            ::testing::TempDir() + "/agent_no_world.log");
  ASSERT_TRUE(agent.is_ok());
  EXPECT_EQ(agent->wait_for(std::chrono::seconds(30)), 3);
}

}  // namespace
}  // namespace actformer
