#include "datasets/opv2v_writer.h"

#include <yaml-cpp/yaml.h>

#include "datasets/carla_math.h"
#include "datasets/image_file.h"
#include "datasets/opv2v_dataset.h"
#include "datasets/text_file.h"

namespace actformer::datasets {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kKmhPerMps = 3.6;

void emit_list(YAML::Emitter& out, const double* values, int count) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < count; ++i) out << values[i];
  out << YAML::EndSeq;
}

void emit_pose(YAML::Emitter& out, const char* key, const CarlaPose& pose) {
  out << YAML::Key << key << YAML::Value;
  emit_list(out, pose.data(), 6);
}

void emit_matrix(YAML::Emitter& out, const char* key, const Eigen::MatrixXd& m) {
  out << YAML::Key << key << YAML::Value << YAML::BeginSeq;
  for (int r = 0; r < m.rows(); ++r) {
    const Eigen::VectorXd row = m.row(r).transpose();
    emit_list(out, row.data(), static_cast<int>(row.size()));
  }
  out << YAML::EndSeq;
}

bool integer_id(const std::string& id) {
  if (id.empty() || id.size() > 12) return false;
  for (std::size_t i = 0; i < id.size(); ++i) {
    if (!(std::isdigit(static_cast<unsigned char>(id[i])) || (i == 0 && id[i] == '-' && id.size() > 1))) return false;
  }
  return true;
}

}  // namespace

Opv2vWriter::Opv2vWriter(std::string root, std::string split, std::string scenario, double lidar_height)
    : folder_(root + "/" + split + "/" + scenario), lidar_height_(lidar_height) {}

Status Opv2vWriter::add_frame(uint64_t index, const std::vector<CavCapture>& cavs, const std::vector<RecordedBox>& boxes) {
  for (const RecordedBox& box : boxes) {
    if (!integer_id(box.instance)) return Status::invalid_argument("an OPV2V vehicle id must be an integer, got '" + box.instance + "'");
  }
  for (const CavCapture& cav : cavs) {
    if (cav.frame == nullptr) return Status::invalid_argument("cav " + std::to_string(cav.cav_id) + " has no camera frame");
    const std::string cav_folder = folder_ + "/" + std::to_string(cav.cav_id);
    const geometry::Mat4& world_T_vehicle = cav.frame->world_T_vehicle;
    geometry::Mat4 vehicle_T_lidar = geometry::Mat4::Identity();
    vehicle_T_lidar(2, 3) = lidar_height_;
    const CarlaPose ego = carla_pose_of(carla_of_project(world_T_vehicle));
    const CarlaPose lidar = carla_pose_of(carla_of_project(world_T_vehicle * vehicle_T_lidar));

    YAML::Emitter out;
    out.SetDoublePrecision(17);
    out << YAML::BeginMap;
    for (std::size_t i = 0; i < cav.frame->cameras.size(); ++i) {
      const vehicle::CameraImage& image = cav.frame->cameras[i];
      const Status written = write_camera_image(cav_folder + "/" + opv2v_index_name(index) + "_camera" + std::to_string(i) + ".png", image.bgr, ImageEncoding::kPng);
      if (!written.is_ok()) return written;
      const CarlaPose cords = carla_pose_of(carla_of_project_camera(world_T_vehicle * image.camera.vehicle_T_camera));
      const geometry::Mat4 extrinsic = geometry::inverse_rigid(carla_x_to_world(cords)) * carla_x_to_world(lidar);
      out << YAML::Key << ("camera" + std::to_string(i)) << YAML::Value << YAML::BeginMap;
      emit_pose(out, "cords", cords);
      emit_matrix(out, "extrinsic", extrinsic);
      emit_matrix(out, "intrinsic", image.camera.intrinsics());
      out << YAML::EndMap;
    }
    out << YAML::Key << "ego_speed" << YAML::Value << cav.speed_mps * kKmhPerMps;
    emit_pose(out, "lidar_pose", lidar);
    emit_pose(out, "predicted_ego_pos", ego);
    emit_pose(out, "true_ego_pos", ego);
    out << YAML::Key << "vehicles" << YAML::Value << YAML::BeginMap;
    for (const RecordedBox& box : boxes) {
      if (box.instance == std::to_string(cav.cav_id) || (box.object_class != BoxClass::kCar && box.object_class != BoxClass::kTruck)) continue;
      const double location[3] = {box.center.x(), -box.center.y(), box.center.z() - 0.5 * box.size.z()};
      const double center[3] = {0.0, 0.0, 0.5 * box.size.z()};
      const double angle[3] = {0.0, -box.yaw * 180.0 / kPi, 0.0};
      const double extent[3] = {0.5 * box.size.x(), 0.5 * box.size.y(), 0.5 * box.size.z()};
      out << YAML::Key << std::stoll(box.instance) << YAML::Value << YAML::BeginMap;
      out << YAML::Key << "angle" << YAML::Value;
      emit_list(out, angle, 3);
      out << YAML::Key << "center" << YAML::Value;
      emit_list(out, center, 3);
      out << YAML::Key << "extent" << YAML::Value;
      emit_list(out, extent, 3);
      out << YAML::Key << "location" << YAML::Value;
      emit_list(out, location, 3);
      out << YAML::Key << "speed" << YAML::Value << box.speed_mps * kKmhPerMps;
      out << YAML::EndMap;
    }
    out << YAML::EndMap << YAML::EndMap;
    if (!out.good()) return Status::invalid_argument("cannot emit the YAML of cav " + std::to_string(cav.cav_id) + ": " + out.GetLastError());
    const Status written = write_text_file(cav_folder + "/" + opv2v_index_name(index) + ".yaml", std::string(out.c_str()) + "\n");
    if (!written.is_ok()) return written;
  }
  return Status::ok();
}

}  // namespace actformer::datasets
