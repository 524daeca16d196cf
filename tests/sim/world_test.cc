// The world: determinism, lane following, plausible motion.

#include <gtest/gtest.h>

#include "common/pubsub/messages.h"
#include "common/config/scenario_loader.h"
#include "sim_harness/render/scene_renderer.h"
#include "sim_harness/scenarios/builtin_scenarios.h"

namespace actformer::sim {
namespace {

std::vector<uint8_t> serialize(const msg::WorldState& state) {
  return pubsub::type_support<msg::WorldState>().serialize(&state);
}

bool same_image(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         std::equal(a.datastart, a.dataend, b.datastart);
}

TEST(World, SameSeedGivesIdenticalStatesAndRenders) {
  for (const std::string name : {"intersection", "highway_merge"}) {
    auto scenario = load_scenario(name);
    ASSERT_TRUE(scenario.is_ok());
    auto a = World::create(*scenario), b = World::create(*scenario);
    ASSERT_TRUE(a.is_ok() && b.is_ok());
    for (int f = 0; f < 25; ++f) {
      ASSERT_EQ(serialize(a->to_message()), serialize(b->to_message())) << name << " frame " << f;
      a->step();
      b->step();
    }
    const auto rig = config::camera_rig_of(*scenario);
    const SceneRenderer ra(a->town()), rb(b->town());
    std::vector<CameraBuffers> ba, bb;
    ra.render_rig(rig, a->vehicle_pose(1), a->actors(), 1, ba);
    rb.render_rig(rig, b->vehicle_pose(1), b->actors(), 1, bb);
    for (std::size_t i = 0; i < rig.size(); ++i) {
      EXPECT_TRUE(same_image(ba[i].rgb, bb[i].rgb));
      EXPECT_TRUE(same_image(ba[i].depth, bb[i].depth));
      EXPECT_TRUE(same_image(ba[i].instance, bb[i].instance));
    }
  }
}

TEST(World, AnotherSeedGivesAnotherWorld) {
  auto scenario = load_scenario("intersection");
  auto a = World::create(*scenario);
  scenario->set_seed(77);
  auto b = World::create(*scenario);
  a->step();
  b->step();
  EXPECT_NE(serialize(a->to_message()), serialize(b->to_message()));
}

double distance_to_paths(const Eigen::Vector2d& p, const std::vector<Path>& paths) {
  double best = 1e9;
  for (const Path& path : paths) best = std::min(best, (path.line.point_at(path.line.project(p)) - p).norm());
  return best;
}

TEST(World, ActorsStayOnTheirPathsAtPlausibleSpeeds) {
  for (const std::string& name : builtin_scenario_names()) {
    auto scenario = load_scenario(name);
    auto world = World::create(*scenario);
    ASSERT_TRUE(world.is_ok()) << name << ": " << world.status().message();
    for (const Path& path : world->town().drive) EXPECT_FALSE(path.successors.empty()) << name << ": dead-end lane";
    const double dt = 1.0 / scenario->rate_hz();
    std::vector<ActorBox> before = world->actors();
    for (int f = 0; f < 40; ++f) {
      world->step();
      const std::vector<ActorBox> now = world->actors();
      for (std::size_t i = 0; i < now.size(); ++i) {
        const ActorBox& a = now[i];
        const bool walks = a.actor_class == ActorClass::kPedestrian;
        const auto& paths = walks ? world->town().walk : world->town().drive;
        ASSERT_LT(distance_to_paths(a.center.head<2>(), paths), 0.05) << name << " actor " << a.id;
        ASSERT_DOUBLE_EQ(a.center.z(), 0.5 * a.size.z());
        const double moved = (a.center - before[i].center).norm();
        ASSERT_LE(moved, 40.0 * dt + 1e-6) << name << " actor " << a.id << " jumped";
        ASSERT_LE(a.velocity.norm(), 40.0);
      }
      before = now;
    }
  }
}

TEST(World, ConnectedVehiclesComeFirstAndSpawnWhereAsked) {
  auto scenario = load_scenario("intersection");
  auto world = World::create(*scenario);
  const auto actors = world->actors();
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(actors[k].connected);
  for (std::size_t k = 5; k < actors.size(); ++k) EXPECT_FALSE(actors[k].connected);
  EXPECT_NEAR(actors[0].center.x(), 40.0, 0.01);
  EXPECT_NEAR(actors[0].center.y(), 68.25, 0.01);
  EXPECT_NEAR(actors[0].yaw, 0.0, 1e-9);
  const geometry::Mat4 pose = world->vehicle_pose(0);
  EXPECT_NEAR(pose(0, 3), 40.0, 0.01);
  EXPECT_EQ(pose(2, 3), 0.0);
}

TEST(World, SpawnFarFromLanesIsRejected) {
  auto scenario = load_scenario("intersection");
  scenario->mutable_connected()->mutable_spawn(0)->set_x_m(1000);
  auto world = World::create(*scenario);
  ASSERT_FALSE(world.is_ok());
  EXPECT_NE(world.status().message().find("connected.spawn[0]"), std::string::npos) << world.status().message();
}

TEST(World, LastFrameIsFlagged) {
  auto scenario = load_scenario("intersection");
  scenario->set_frames(3);
  auto world = World::create(*scenario);
  EXPECT_FALSE(world->to_message().last_frame());
  world->step();
  world->step();
  EXPECT_TRUE(world->to_message().last_frame());
  EXPECT_EQ(world->to_message().sim_time_ns(), 400'000'000u);
}

}  // namespace
}  // namespace actformer::sim
