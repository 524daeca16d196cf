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

int main(int argc, char** argv) {
  using namespace actformer;
  CLI::App app{"Render one vehicle's cameras and a top view of one frame to a PNG"};
  std::string scenario_name = sim::kDefaultScenario, out = "frame.png";
  int vehicle = 0, frame = 0, camera = 0;
  bool no_effects = false;
  std::vector<uint64_t> appearance_seeds;
  app.add_option("--scenario", scenario_name, "built-in name (" + fmt::format("{}", fmt::join(sim::builtin_scenario_names(), ", ")) + ") or .pbtxt path");
  app.add_option("--vehicle", vehicle, "connected vehicle index (0 = ego)")->check(CLI::NonNegativeNumber);
  app.add_option("--frame", frame, "frame to render")->check(CLI::NonNegativeNumber);
  app.add_option("--out", out, "PNG path");
  app.add_flag("--no-effects", no_effects, "leave out the sensor effects (range blur, noise)");
  app.add_option("--appearance-seeds", appearance_seeds, "tile camera --camera under these scene appearance seeds")
      ->delimiter(',');
  app.add_option("--camera", camera, "camera index for --appearance-seeds")->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);

  auto scenario = sim::load_scenario(scenario_name);
  if (!scenario.is_ok()) {
    spdlog::error("{}", scenario.status().message());
    return 2;
  }
  if (vehicle >= scenario->connected().count()) {
    spdlog::error("--vehicle {}: the scenario has {} connected vehicles", vehicle, scenario->connected().count());
    return 2;
  }
  if (frame >= scenario->frames()) {
    spdlog::error("--frame {}: the scenario has {} frames", frame, scenario->frames());
    return 2;
  }
  auto world = sim::World::create(*scenario);
  if (!world.is_ok()) {
    spdlog::error("{}", world.status().message());
    return 2;
  }
  for (int f = 0; f < frame; ++f) world->step();

  const auto rig = config::camera_rig_of(*scenario);
  const geometry::Mat4 world_T_vehicle = world->vehicle_pose(vehicle);
  const auto actors = world->actors();
  const auto names = config::camera_names_of(*scenario);
  // One rig render under an appearance, as the vehicle's camera images look.
  auto render = [&](const sim::SceneAppearance& appearance, std::vector<sim::CameraBuffers>& buffers) {
    sim::SceneRenderer(world->town(), appearance).render_rig(rig, world_T_vehicle, actors, static_cast<uint32_t>(vehicle), buffers);
    for (std::size_t i = 0; i < rig.size() && !no_effects; ++i) {
      const uint64_t stream = sim::camera_image_stream(static_cast<uint32_t>(vehicle), world->frame_id(), static_cast<uint32_t>(i));
      sim::apply_camera_effects(appearance, stream, buffers[i].depth, buffers[i].rgb);
    }
  };
  std::vector<sim::CameraBuffers> buffers;
  if (!appearance_seeds.empty()) {
    if (camera >= static_cast<int>(rig.size())) {
      spdlog::error("--camera {}: the rig has {} cameras", camera, rig.size());
      return 2;
    }
    std::vector<cv::Mat> tiles;
    std::vector<std::string> labels;
    for (uint64_t seed : appearance_seeds) {
      render(sim::appearance_for_scene(seed), buffers);
      tiles.push_back(buffers[camera].rgb.clone());
      labels.push_back(names[camera] + ", appearance seed " + std::to_string(seed));
    }
    const cv::Mat picture = sim::tile_cameras(tiles, labels, static_cast<int>(tiles.size()));
    if (!cv::imwrite(out, picture)) {
      spdlog::error("cannot write {}", out);
      return 2;
    }
    spdlog::info("wrote {} ({}x{}): camera {} of vehicle {}, frame {}, {} appearances", out, picture.cols, picture.rows,
                 names[camera], vehicle, frame, tiles.size());
    return 0;
  }
  render(sim::appearance_for_scene(scenario->seed()), buffers);
  std::vector<cv::Mat> images;
  for (std::size_t i = 0; i < rig.size(); ++i) {
    sim::draw_ground_truth(rig[i], world_T_vehicle * rig[i].vehicle_T_camera, actors, buffers[i]);
    images.push_back(buffers[i].rgb);
  }
  const cv::Mat cameras = sim::tile_cameras(images, names, 3);
  const Eigen::Vector2d center = world_T_vehicle.topRightCorner<2, 1>();
  const cv::Mat top = sim::draw_top_view(*world, center, 70.0, cameras.rows, vehicle);
  cv::Mat picture;
  cv::hconcat(cameras, top, picture);
  if (!cv::imwrite(out, picture)) {
    spdlog::error("cannot write {}", out);
    return 2;
  }
  spdlog::info("wrote {} ({}x{}): scenario '{}', vehicle {}, frame {}", out, picture.cols, picture.rows, scenario->name(),
               vehicle, frame);
  return 0;
}
