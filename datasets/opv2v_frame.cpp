#include "datasets/opv2v_frame.h"

#include <cmath>
#include <exception>

#include <yaml-cpp/yaml.h>

namespace actformer::datasets {
namespace {

// The deepest flow nesting ([ and {) a frame file may have; real ones have 3.
constexpr int kMaxFlowDepth = 32;

bool flow_too_deep(const std::string& text) {
  int depth = 0;
  for (char c : text) {
    if (c == '[' || c == '{') {
      if (++depth > kMaxFlowDepth) return true;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return false;
}

class Fields {
 public:
  explicit Fields(std::string file) : file_(std::move(file)) {}

  void fail(const std::string& field, const std::string& problem) {
    if (status_.is_ok()) status_ = Status::invalid_argument(file_ + ": field '" + field + "': " + problem);
  }
  bool ok() const { return status_.is_ok(); }
  const Status& status() const { return status_; }

  std::vector<double> numbers(const YAML::Node& node, const std::string& field, std::size_t count) {
    std::vector<double> out;
    if (!node.IsDefined() || node.IsNull()) {
      fail(field, "missing");
      return out;
    }
    if (!node.IsSequence() || node.size() != count) {
      fail(field, "must be a list of " + std::to_string(count) + " numbers");
      return out;
    }
    for (std::size_t i = 0; i < count; ++i) {
      double v = 0;
      const YAML::Node item = node[i];
      if (!item.IsScalar() || !YAML::convert<double>::decode(item, v)) {
        fail(field, "entry " + std::to_string(i) + " is not a number");
        return {};
      }
      if (!std::isfinite(v)) {
        fail(field, "entry " + std::to_string(i) + " is not finite (NaN or infinite)");
        return {};
      }
      out.push_back(v);
    }
    return out;
  }

  template <std::size_t N>
  std::array<double, N> fixed(const YAML::Node& node, const std::string& field) {
    std::array<double, N> out{};
    const std::vector<double> v = numbers(node, field, N);
    for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i];
    return out;
  }

  Eigen::Vector3d vec3(const YAML::Node& node, const std::string& field) {
    const auto a = fixed<3>(node, field);
    return {a[0], a[1], a[2]};
  }

  // A matrix as a list of rows.
  Eigen::MatrixXd matrix(const YAML::Node& node, const std::string& field, int rows, int cols) {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(rows, cols);
    if (!node.IsDefined() || !node.IsSequence() || node.size() != static_cast<std::size_t>(rows)) {
      fail(field, node.IsDefined() ? "must be a " + std::to_string(rows) + " x " + std::to_string(cols) + " matrix (a list of rows)" : "missing");
      return m;
    }
    for (int r = 0; r < rows && ok(); ++r) {
      const std::vector<double> row = numbers(node[static_cast<std::size_t>(r)], field + "[" + std::to_string(r) + "]", static_cast<std::size_t>(cols));
      for (std::size_t c = 0; c < row.size(); ++c) m(r, static_cast<int>(c)) = row[c];
    }
    return m;
  }

 private:
  std::string file_;
  Status status_;
};

void read_camera(Fields& f, const YAML::Node& node, const std::string& key, Opv2vCavFrame& frame) {
  if (!node.IsMap()) return f.fail(key, "must be a mapping with cords, intrinsic and extrinsic");
  Opv2vCamera camera;
  camera.cords = f.fixed<6>(node["cords"], key + ".cords");
  camera.intrinsic = f.matrix(node["intrinsic"], key + ".intrinsic", 3, 3);
  camera.extrinsic = f.matrix(node["extrinsic"], key + ".extrinsic", 4, 4);
  if (f.ok()) {
    const Status rigid = geometry::validate_rigid_transform(camera.extrinsic, key + ".extrinsic");
    if (!rigid.is_ok()) f.fail(key + ".extrinsic", "not a rigid transform (" + rigid.message() + ")");
  }
  frame.cameras.push_back(camera);
}

void read_vehicles(Fields& f, const YAML::Node& node, Opv2vCavFrame& frame) {
  if (!node.IsDefined() || node.IsNull()) return;  // no vehicles around
  if (!node.IsMap()) return f.fail("vehicles", "must be a mapping of vehicle id to box");
  for (auto it = node.begin(); it != node.end() && f.ok(); ++it) {
    // Copies: the iterator's pair is a temporary, a reference to its members would dangle.
    const YAML::Node key = it->first;
    const YAML::Node box = it->second;
    if (!key.IsScalar()) return f.fail("vehicles", "a vehicle id must be a scalar");
    Opv2vVehicle v;
    v.id = key.Scalar();
    const std::string field = "vehicles." + v.id;
    if (!box.IsMap()) return f.fail(field, "must be a mapping with location, center, angle, extent");
    v.location = f.vec3(box["location"], field + ".location");
    v.center = f.vec3(box["center"], field + ".center");
    v.angle = f.vec3(box["angle"], field + ".angle");
    v.extent = f.vec3(box["extent"], field + ".extent");
    if (f.ok() && (v.extent.array() <= 0).any()) f.fail(field + ".extent", "half sizes must be positive");
    if (box["speed"].IsDefined() && !(box["speed"].IsScalar() && YAML::convert<double>::decode(box["speed"], v.speed) && std::isfinite(v.speed))) {
      f.fail(field + ".speed", "must be a finite number");
    }
    frame.vehicles.push_back(std::move(v));
  }
}

}  // namespace

Result<Opv2vCavFrame> parse_opv2v_frame(const std::string& text, const std::string& file) {
  if (flow_too_deep(text)) return Status::invalid_argument(file + ": nested deeper than " + std::to_string(kMaxFlowDepth) + " levels");
  Fields f(file);
  Opv2vCavFrame frame;
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) return Status::invalid_argument(file + ": must be a YAML mapping of fields");
    frame.true_ego_pos = f.fixed<6>(root["true_ego_pos"], "true_ego_pos");
    frame.lidar_pose = f.fixed<6>(root["lidar_pose"], "lidar_pose");
    for (int i = 0; f.ok() && i < 64; ++i) {
      const std::string key = "camera" + std::to_string(i);
      const YAML::Node camera = root[key];
      if (!camera.IsDefined()) {
        if (i == 0) f.fail("camera0", "missing: the vehicle has no cameras");
        break;
      }
      read_camera(f, camera, key, frame);
    }
    if (f.ok()) read_vehicles(f, root["vehicles"], frame);
  } catch (const YAML::Exception& e) {
    return Status::invalid_argument(file + ": not valid YAML: " + e.what());
  } catch (const std::exception& e) {
    return Status::invalid_argument(file + ": cannot read: " + e.what());
  }
  if (!f.ok()) return f.status();
  return frame;
}

}  // namespace actformer::datasets
