// Seeded appearance: lighting and actor paints from the scene seed, the
// per-image sensor effects (range blur, noise), and that neither touches
// what the simulated backbone reads (depth, instance, its features).

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include <opencv2/core.hpp>

#include "sim_harness/render/camera_effects.h"
#include "sim_harness/render/scene_renderer.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/sensors/simulated_sensors.h"

namespace actformer::sim {
namespace {

bool same_bytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  const cv::Mat ca = a.isContinuous() ? a : a.clone(), cb = b.isContinuous() ? b : b.clone();
  return std::memcmp(ca.data, cb.data, ca.total() * ca.elemSize()) == 0;
}

// A scenario at a small resolution, a few frames of its world in a history.
struct Fixture {
  config::Scenario scenario;
  std::shared_ptr<WorldHistory> history = std::make_shared<WorldHistory>();
  std::optional<World> world;

  explicit Fixture(uint64_t seed = 1, int frames = 3) {
    scenario = *load_scenario("intersection");
    scenario.set_seed(seed);
    scenario.mutable_rig()->set_image_width(320);
    scenario.mutable_rig()->set_image_height(180);
    auto created = World::create(scenario);
    EXPECT_TRUE(created.is_ok());
    world.emplace(std::move(created).value());
    for (int f = 0; f < frames; ++f) {
      auto frame = std::make_shared<WorldFrame>();
      frame->frame_id = world->frame_id();
      frame->actors = world->actors();
      history->push(frame);
      world->step();
    }
  }
};

TEST(Appearance, SameSeedGivesIdenticalImageBytes) {
  Fixture fixture;
  const VehicleRenderer a(fixture.scenario, 1, fixture.history), b(fixture.scenario, 1, fixture.history);
  auto ra = a.render_camera_images(2), rb = b.render_camera_images(2), again = a.render_camera_images(2);
  ASSERT_TRUE(ra.is_ok() && rb.is_ok() && again.is_ok());
  ASSERT_EQ(ra->buffers.size(), 6u);
  for (std::size_t i = 0; i < ra->buffers.size(); ++i) {
    EXPECT_TRUE(same_bytes(ra->buffers[i].rgb, rb->buffers[i].rgb)) << "camera " << i;
    EXPECT_TRUE(same_bytes(ra->buffers[i].rgb, again->buffers[i].rgb)) << "camera " << i;
  }
  // Another frame is another noise draw, even where the scene barely moved.
  auto other = a.render_camera_images(1);
  ASSERT_TRUE(other.is_ok());
  EXPECT_FALSE(same_bytes(ra->buffers[0].rgb, other->buffers[0].rgb));
}

TEST(Appearance, SceneSeedsGiveOtherLighting) {
  std::set<double> azimuths, exposures;
  int dim = 0;
  constexpr int kSeeds = 300;
  for (uint64_t seed = 0; seed < kSeeds; ++seed) {
    const SceneAppearance a = appearance_for_scene(seed);
    EXPECT_EQ(a.seed, appearance_for_scene(seed).seed);
    EXPECT_GE(a.sun_elevation_rad, 10 * M_PI / 180 - 1e-9);
    EXPECT_LE(a.sun_elevation_rad, 70 * M_PI / 180 + 1e-9);
    EXPECT_GT(a.exposure, 0.3);
    EXPECT_LE(a.exposure, 2.5);
    const double ground = shade_factor(a, Eigen::Vector3d::UnitZ());
    EXPECT_GE(ground, 0.45 - 1e-9);
    EXPECT_LE(ground, 1.1 + 1e-9);
    EXPECT_GE(a.ambient, 0.25);
    EXPECT_LE(a.ambient, 0.55);
    EXPECT_NEAR(sun_direction(a).norm(), 1.0, 1e-12);
    azimuths.insert(a.sun_azimuth_rad);
    exposures.insert(a.exposure);
    dim += ground < 0.7;
  }
  EXPECT_EQ(azimuths.size(), static_cast<std::size_t>(kSeeds));
  EXPECT_GE(exposures.size(), static_cast<std::size_t>(kSeeds * 9 / 10)) << "a few hit the gain limit";
  EXPECT_GT(dim, kSeeds / 10) << "some scenes are dim";
  EXPECT_LT(dim, kSeeds / 3);
}

TEST(Appearance, DepthAndInstanceDoNotDependOnAppearance) {
  Fixture fixture;
  const auto rig = config::camera_rig_of(fixture.scenario);
  const auto actors = fixture.world->actors();
  const SceneRenderer plain(fixture.world->town());
  std::vector<CameraBuffers> reference;
  plain.render_rig(rig, fixture.world->vehicle_pose(1), actors, 1, reference);
  for (uint64_t seed : {1u, 2u, 99u}) {
    const SceneRenderer lit(fixture.world->town(), appearance_for_scene(seed));
    std::vector<CameraBuffers> buffers;
    lit.render_rig(rig, fixture.world->vehicle_pose(1), actors, 1, buffers);
    for (std::size_t i = 0; i < rig.size(); ++i) {
      EXPECT_TRUE(same_bytes(buffers[i].depth, reference[i].depth)) << "seed " << seed << " camera " << i;
      EXPECT_TRUE(same_bytes(buffers[i].instance, reference[i].instance)) << "seed " << seed << " camera " << i;
      EXPECT_FALSE(same_bytes(buffers[i].rgb, reference[i].rgb)) << "seed " << seed << " camera " << i;
    }
  }
}

TEST(Appearance, ActorPaintsVaryAcrossActorsAndSeedsAndIgnoreConnected) {
  const SceneAppearance scene = appearance_for_scene(5);
  std::set<int> car_paints;
  std::set<std::array<uchar, 3>> colors;
  for (uint32_t id = 0; id < 60; ++id) {
    ActorBox car;
    car.id = id;
    car_paints.insert(actor_palette_index(scene, car));
    const cv::Vec3b c = actor_color(scene, car);
    colors.insert({c[0], c[1], c[2]});
    ActorBox connected = car;
    connected.connected = true;
    EXPECT_EQ(actor_color(scene, connected), c) << "connected vehicles are painted like any car";
  }
  EXPECT_GE(car_paints.size(), 9u);
  EXPECT_GE(colors.size(), 55u) << "paints get a per-actor variation";

  // The ego (actor 0, connected) over many scenes: many paints, no fixed colour.
  std::map<int, int> ego_paints;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    ActorBox ego;
    ego.connected = true;
    ++ego_paints[actor_palette_index(appearance_for_scene(seed), ego)];
  }
  EXPECT_GE(ego_paints.size(), 10u);
  for (const auto& [paint, count] : ego_paints) EXPECT_LT(count, 200 / 3) << "paint " << paint;

  // Each class draws from its own palette.
  for (ActorClass cls : {ActorClass::kPedestrian, ActorClass::kTruck, ActorClass::kCyclist}) {
    std::set<int> paints;
    for (uint32_t id = 0; id < 80; ++id) {
      ActorBox actor;
      actor.id = id;
      actor.actor_class = cls;
      const int index = actor_palette_index(scene, actor);
      EXPECT_GE(index, 0);
      EXPECT_LT(index, palette_size(cls));
      paints.insert(index);
    }
    EXPECT_GE(paints.size(), 6u) << "class " << static_cast<int>(cls);
  }
}

TEST(Appearance, RenderedConnectedVehicleIsNotGreen) {
  // The old renderer painted every connected vehicle (60, 210, 60); now the
  // ego's pixels seen from a partner follow its paint, whatever it is.
  int distinct = 0;
  std::set<std::array<int, 3>> seen;
  for (uint64_t seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    const SceneAppearance scene = appearance_for_scene(seed);
    ActorBox ego;
    ego.connected = true;
    ego.size = {4.5, 1.9, 1.5};
    ego.center = {12, 0, 0.75};
    Town town;
    town.ground.push_back({{Eigen::Vector2d(-100, -100), Eigen::Vector2d(100, -100), Eigen::Vector2d(100, 100),
                            Eigen::Vector2d(-100, 100)},
                           Surface::kRoad});
    const SceneRenderer renderer(town, scene);
    geometry::PinholeCamera cam;
    cam.width = 320, cam.height = 180, cam.fx = cam.fy = 200, cam.cx = 160, cam.cy = 90;
    CameraBuffers out;
    renderer.render(cam, geometry::camera_mount({0, 0, 1.6}, 0.0, 0.05), {ego}, std::nullopt, out);
    const cv::Scalar mean = cv::mean(out.rgb, out.instance == actor_instance(0));
    EXPECT_FALSE(mean[1] > mean[0] + 60 && mean[1] > mean[2] + 60) << "seed " << seed << " ego looks green";
    distinct += seen.insert({int(mean[0]), int(mean[1]), int(mean[2])}).second;
  }
  EXPECT_GE(distinct, 4);
}

// Synthetic buffers: a textured image whose left half is near, right half far, top rows sky.
CameraBuffers textured(int width, int height) {
  CameraBuffers b;
  b.rgb.create(height, width, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(b.rgb, cv::RNG::UNIFORM, 20, 236);
  b.depth.create(height, width, CV_32F);
  b.depth.colRange(0, width / 2).setTo(10.0f);
  b.depth.colRange(width / 2, width).setTo(150.0f);
  b.depth.rowRange(0, height / 8).setTo(std::numeric_limits<float>::infinity());
  b.instance = cv::Mat::zeros(height, width, CV_32S);
  return b;
}

TEST(CameraEffects, NoiseIsSeededChangesPixelsAndIsBounded) {
  SceneAppearance scene = appearance_for_scene(8);
  scene.blur_max_weight = 0;  // noise only
  const CameraBuffers base = textured(400, 225);
  cv::Mat a = base.rgb.clone(), b = base.rgb.clone(), c = base.rgb.clone();
  apply_camera_effects(scene, camera_image_stream(1, 10, 2), base.depth, a);
  apply_camera_effects(scene, camera_image_stream(1, 10, 2), base.depth, b);
  apply_camera_effects(scene, camera_image_stream(1, 10, 3), base.depth, c);
  EXPECT_TRUE(same_bytes(a, b));
  EXPECT_FALSE(same_bytes(a, c));
  EXPECT_NE(camera_image_stream(1, 10, 2), camera_image_stream(2, 10, 2));
  EXPECT_NE(camera_image_stream(1, 10, 2), camera_image_stream(1, 11, 2));

  cv::Mat diff;
  cv::subtract(a, base.rgb, diff, cv::noArray(), CV_32F);
  double lo = 0, hi = 0;
  cv::minMaxLoc(diff.reshape(1), &lo, &hi);
  EXPECT_LE(std::max(-lo, hi), noise_bound(scene));
  EXPECT_GT(hi, 2 * scene.noise_sigma) << "the noise reaches its tails";
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff.reshape(1), mean, stddev);
  EXPECT_NEAR(mean[0], 0.0, 0.1);
  EXPECT_NEAR(stddev[0], scene.noise_sigma, 0.15 * scene.noise_sigma + 0.3);
  EXPECT_GT(cv::countNonZero(diff.reshape(1) != 0), static_cast<int>(0.5 * diff.total() * 3));
}

TEST(CameraEffects, BlurOnlyAffectsFarPixels) {
  SceneAppearance scene = appearance_for_scene(8);
  scene.noise_sigma = 0;  // blur only
  const CameraBuffers base = textured(400, 225);
  cv::Mat out = base.rgb.clone();
  apply_camera_effects(scene, 7, base.depth, out);
  int near_changed = 0, far_changed = 0, far = 0;
  for (int y = 0; y < base.rgb.rows; ++y) {
    for (int x = 0; x < base.rgb.cols; ++x) {
      const bool moved = out.at<cv::Vec3b>(y, x) != base.rgb.at<cv::Vec3b>(y, x);
      if (base.depth.at<float>(y, x) < scene.blur_start_m) {
        near_changed += moved;
      } else {
        ++far;
        far_changed += moved;
      }
    }
  }
  EXPECT_EQ(near_changed, 0);
  EXPECT_GT(far_changed, 0.9 * far) << "a far textured pixel is smoothed";

  // With noise, a near pixel moves by the noise only.
  const SceneAppearance noisy = appearance_for_scene(8);
  cv::Mat with_noise = base.rgb.clone();
  apply_camera_effects(noisy, 7, base.depth, with_noise);
  const cv::Rect near_part(0, base.rgb.rows / 8, base.rgb.cols / 2, base.rgb.rows - base.rgb.rows / 8);
  cv::Mat diff;
  cv::absdiff(with_noise(near_part), base.rgb(near_part), diff);
  double hi = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &hi);
  EXPECT_LE(hi, noise_bound(noisy));
  EXPECT_GT(hi, 0);
}

TEST(CameraEffects, CaptureAndRenderHaveNoEffectsGrabHasThem) {
  Fixture fixture;
  auto model = features::load_feature_model();
  ASSERT_TRUE(model.is_ok());
  const VehicleRenderer renderer(fixture.scenario, 1, fixture.history);
  SimulatedSensors sensors(fixture.scenario, 1, fixture.history, *model);
  SimulatedCameras cameras(fixture.scenario, 1, fixture.history);
  vehicle::FrameTick tick;
  tick.frame_id = 2;

  auto plain = renderer.render(2);
  auto effected = renderer.render_camera_images(2);
  ASSERT_TRUE(plain.is_ok() && effected.is_ok());
  // grab hands out exactly the trainer's pixels.
  auto grabbed = cameras.grab(tick);
  ASSERT_TRUE(grabbed.is_ok());
  ASSERT_EQ(grabbed->cameras.size(), effected->buffers.size());
  for (std::size_t i = 0; i < effected->buffers.size(); ++i) {
    EXPECT_TRUE(same_bytes(grabbed->cameras[i].bgr, effected->buffers[i].rgb)) << "camera " << i;
    EXPECT_FALSE(same_bytes(plain->buffers[i].rgb, effected->buffers[i].rgb)) << "camera " << i;
    EXPECT_TRUE(same_bytes(plain->buffers[i].depth, effected->buffers[i].depth));
    EXPECT_TRUE(same_bytes(plain->buffers[i].instance, effected->buffers[i].instance));
  }

  // capture's features are the backbone's on the buffers without effects.
  auto captured = sensors.capture(tick);
  ASSERT_TRUE(captured.is_ok());
  const SimulatedBackbone backbone(*model);
  RenderedFrame input;
  input.vehicle_id = 1;
  input.frame_id = 2;
  input.actors = &plain->world->actors;
  const auto& rig = renderer.rig();
  for (std::size_t i = 0; i < rig.size(); ++i) {
    input.views.push_back({static_cast<uint32_t>(i), renderer.names()[i], rig[i], plain->world_T_vehicle * rig[i].vehicle_T_camera,
                           &plain->buffers[i]});
  }
  auto expected = backbone.run(input);
  ASSERT_TRUE(expected.is_ok());
  ASSERT_EQ(captured->cameras.size(), expected->size());
  for (std::size_t i = 0; i < expected->size(); ++i) {
    const auto& got = captured->cameras[i].map;
    const auto& want = (*expected)[i].map;
    ASSERT_EQ(got.data.size(), want.data.size());
    EXPECT_EQ(std::memcmp(got.data.data(), want.data.data(), got.data.size() * sizeof(float)), 0) << "camera " << i;
  }
}

}  // namespace
}  // namespace actformer::sim
