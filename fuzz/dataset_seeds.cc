#include "fuzz/dataset_seeds.h"

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "common/geometry/pinhole_camera.h"
#include "datasets/nuscenes_tables.h"
#include "datasets/opv2v_writer.h"
#include "datasets/text_file.h"
#include "datasets/v2x_sim_writer.h"

namespace actformer::fuzz {
namespace {

namespace fs = std::filesystem;

vehicle::CameraFrame made_up_frame(double x, double yaw) {
  vehicle::CameraFrame frame;
  frame.world_T_vehicle = geometry::make_transform({x, 2.0, 0.0}, yaw);
  for (uint32_t i = 0; i < 2; ++i) {
    geometry::PinholeCamera camera;
    camera.width = 8;
    camera.height = 6;
    camera.fx = camera.fy = geometry::focal_for_fov(1.2, 8);
    camera.cx = 4;
    camera.cy = 3;
    camera.vehicle_T_camera = geometry::camera_mount({1.0, 0.0, 1.6}, i == 0 ? 0.0 : 3.14159, 0.05);
    frame.cameras.push_back({i, i == 0 ? "CAM_FRONT" : "CAM_BACK", camera, cv::Mat(6, 8, CV_8UC3, cv::Scalar(10, 20, 30))});
  }
  return frame;
}

}  // namespace

void write_dataset_seeds(const std::string& out) {
  const fs::path scratch = fs::temp_directory_path() / ("actformer_dataset_seeds_" + std::to_string(::getpid()));
  const vehicle::CameraFrame first = made_up_frame(10.0, 0.3), second = made_up_frame(25.0, -1.0);
  std::vector<datasets::RecordedBox> boxes(2);
  boxes[0] = {"0", "vehicle.car", datasets::BoxClass::kCar, {10.0, 2.0, 0.8}, {4.5, 1.9, 1.6}, 0.3, 5.0};
  boxes[1] = {"1", "human.pedestrian.adult", datasets::BoxClass::kPedestrian, {14.0, 5.0, 0.9}, {0.6, 0.6, 1.8}, 2.0, 1.2};

  datasets::V2xSimWriter v2x(scratch.string() + "/v2x", "v2.0-mini", 1, datasets::ImageEncoding::kPng);
  (void)v2x.add_sample(0, {{1, &first}, {2, &second}}, boxes);
  (void)v2x.add_sample(1, {{1, &second}, {2, &first}}, boxes);
  (void)v2x.finish();
  std::string tables;
  for (const std::string& name : datasets::nuscenes_table_names()) {
    auto text = datasets::read_text_file(scratch.string() + "/v2x/v2.0-mini/" + name + ".json");
    tables += (tables.empty() ? "" : std::string(1, '\0')) + (text.is_ok() ? *text : "[]");
  }
  fs::create_directories(fs::path(out) / "v2x_sim_tables");
  std::ofstream(fs::path(out) / "v2x_sim_tables" / "tables", std::ios::binary) << tables;

  datasets::Opv2vWriter opv2v(scratch.string() + "/opv2v", "test", "2021_08_18_19_48_05");
  (void)opv2v.add_frame(68, {{0, &first, 5.0}, {1, &second, 3.0}}, boxes);
  fs::create_directories(fs::path(out) / "opv2v_frame");
  for (const char* cav : {"0", "1"}) {
    auto text = datasets::read_text_file(scratch.string() + "/opv2v/test/2021_08_18_19_48_05/" + cav + "/000068.yaml");
    if (text.is_ok()) std::ofstream(fs::path(out) / "opv2v_frame" / (std::string("frame_") + cav), std::ios::binary) << *text;
  }
  std::error_code error;
  fs::remove_all(scratch, error);
}

}  // namespace actformer::fuzz
