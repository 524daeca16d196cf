// actformer_render_frame: a PNG of one vehicle at one frame: its six camera
// images with ground-truth boxes, and a BEV top view of the town, the
// actors and the vehicle's camera footprints. The cameras look as the
// vehicle's camera images do (the scene's appearance and sensor effects);
// --no-effects leaves the effects out. --appearance-seeds instead tiles one
// camera of the frame under several scene appearances (same town and traffic).
//
//   actformer_render_frame --scenario intersection --vehicle 0 --frame 10 --out frame.png
//   actformer_render_frame --scenario urban_grid --frame 20 --camera 0 --appearance-seeds 1,2,3 --out docs/figures/appearance.png

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "common/config/scenario_loader.h"
#include "sim_harness/render/camera_effects.h"
#include "sim_harness/render/frame_view.h"
#include "sim_harness/render/scene_renderer.h"
#include "sim_harness/scenarios/builtin_scenarios.h"

namespace {

using namespace actformer;

struct Options {
  std::string scenario = sim::kDefaultScenario, out = "frame.png";
  int vehicle = 0, frame = 0, camera = 0;
  bool no_effects = false;
  std::vector<uint64_t> appearance_seeds;
};

// The scenario's world stepped to the frame, and what the vehicle's rig sees of it.
struct Scene {
  config::Scenario scenario;
  std::unique_ptr<sim::World> world;
  std::vector<geometry::PinholeCamera> rig;
  std::vector<std::string> names;
  geometry::Mat4 world_T_vehicle;
  std::vector<sim::ActorBox> actors;
};

// The options checked against the scenario (vehicle, frame, camera in range), the world stepped.
Result<Scene> scene_of(const Options& o) {
  auto scenario = sim::load_scenario(o.scenario);
  if (!scenario.is_ok()) return scenario.status();
  if (o.vehicle >= scenario->connected().count()) {
    return Status::invalid_argument("--vehicle " + std::to_string(o.vehicle) + ": the scenario has " +
                                    std::to_string(scenario->connected().count()) + " connected vehicles");
  }
  if (o.frame >= scenario->frames()) {
    return Status::invalid_argument("--frame " + std::to_string(o.frame) + ": the scenario has " + std::to_string(scenario->frames()) + " frames");
  }
  auto world = sim::World::create(*scenario);
  if (!world.is_ok()) return world.status();
  Scene scene{*scenario, std::make_unique<sim::World>(std::move(world).value()), config::camera_rig_of(*scenario),
              config::camera_names_of(*scenario), {}, {}};
  if (!o.appearance_seeds.empty() && o.camera >= static_cast<int>(scene.rig.size())) {
    return Status::invalid_argument("--camera " + std::to_string(o.camera) + ": the rig has " + std::to_string(scene.rig.size()) + " cameras");
  }
  for (int f = 0; f < o.frame; ++f) scene.world->step();
  scene.world_T_vehicle = scene.world->vehicle_pose(o.vehicle);
  scene.actors = scene.world->actors();
  return scene;
}

// One rig render under an appearance, as the vehicle's camera images look.
std::vector<sim::CameraBuffers> render(const Scene& scene, const Options& o, const sim::SceneAppearance& appearance) {
  std::vector<sim::CameraBuffers> buffers;
  sim::SceneRenderer(scene.world->town(), appearance).render_rig(scene.rig, scene.world_T_vehicle, scene.actors,
                                                                 static_cast<uint32_t>(o.vehicle), buffers);
  for (std::size_t i = 0; i < scene.rig.size() && !o.no_effects; ++i) {
    const uint64_t stream = sim::camera_image_stream(static_cast<uint32_t>(o.vehicle), scene.world->frame_id(), static_cast<uint32_t>(i));
    sim::apply_camera_effects(appearance, stream, buffers[i].depth, buffers[i].rgb);
  }
  return buffers;
}

// Camera --camera under each appearance seed, side by side.
cv::Mat appearance_tiles(const Scene& scene, const Options& o) {
  std::vector<cv::Mat> tiles;
  std::vector<std::string> labels;
  for (uint64_t seed : o.appearance_seeds) {
    tiles.push_back(render(scene, o, sim::appearance_for_scene(seed))[o.camera].rgb);
    labels.push_back(scene.names[o.camera] + ", appearance seed " + std::to_string(seed));
  }
  return sim::tile_cameras(tiles, labels, static_cast<int>(tiles.size()));
}

// The six cameras with ground-truth boxes beside the top view.
cv::Mat frame_picture(const Scene& scene, const Options& o) {
  std::vector<sim::CameraBuffers> buffers = render(scene, o, sim::appearance_for_scene(scene.scenario.seed()));
  std::vector<cv::Mat> images;
  for (std::size_t i = 0; i < scene.rig.size(); ++i) {
    sim::draw_ground_truth(scene.rig[i], scene.world_T_vehicle * scene.rig[i].vehicle_T_camera, scene.actors, buffers[i]);
    images.push_back(buffers[i].rgb);
  }
  const cv::Mat cameras = sim::tile_cameras(images, scene.names, 3);
  const Eigen::Vector2d center = scene.world_T_vehicle.topRightCorner<2, 1>();
  cv::Mat picture;
  cv::hconcat(cameras, sim::draw_top_view(*scene.world, center, 70.0, cameras.rows, o.vehicle), picture);
  return picture;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Render one vehicle's cameras and a top view of one frame to a PNG"};
  Options o;
  app.add_option("--scenario", o.scenario, "built-in name (" + fmt::format("{}", fmt::join(sim::builtin_scenario_names(), ", ")) + ") or .pbtxt path");
  app.add_option("--vehicle", o.vehicle, "connected vehicle index (0 = ego)")->check(CLI::NonNegativeNumber);
  app.add_option("--frame", o.frame, "frame to render")->check(CLI::NonNegativeNumber);
  app.add_option("--out", o.out, "PNG path");
  app.add_flag("--no-effects", o.no_effects, "leave out the sensor effects (range blur, noise)");
  app.add_option("--appearance-seeds", o.appearance_seeds, "tile camera --camera under these scene appearance seeds")->delimiter(',');
  app.add_option("--camera", o.camera, "camera index for --appearance-seeds")->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);

  auto scene = scene_of(o);
  if (!scene.is_ok()) {
    spdlog::error("{}", scene.status().message());
    return 2;
  }
  const cv::Mat picture = o.appearance_seeds.empty() ? frame_picture(*scene, o) : appearance_tiles(*scene, o);
  if (!cv::imwrite(o.out, picture)) {
    spdlog::error("cannot write {}", o.out);
    return 2;
  }
  spdlog::info("wrote {} ({}x{}): scenario '{}', vehicle {}, frame {}", o.out, picture.cols, picture.rows, scene->scenario.name(), o.vehicle,
               o.frame);
  return 0;
}
