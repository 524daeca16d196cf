#include "common/config/scenario_loader.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/text_format.h>

#include <cmath>
#include <fstream>
#include <set>

#include "common/config/config_file.h"
#include <sstream>

namespace actformer::config {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

class ErrorCollector : public google::protobuf::io::ErrorCollector {
 public:
  explicit ErrorCollector(std::string source) : source_(std::move(source)) {}
  void AddError(int line, int column, const std::string& message) override {
    if (first_.empty()) first_ = source_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
  }
  const std::string& first() const { return first_; }

 private:
  std::string source_;
  std::string first_;
};

// Range checks that name the field: check(value, lo, hi, "town.blocks_x").
class Checker {
 public:
  explicit Checker(std::string source) : source_(std::move(source)) {}
  template <class T>
  void range(T value, T lo, T hi, const std::string& field) {
    if (!error_.empty()) return;
    const bool finite = std::isfinite(static_cast<double>(value));
    if (!finite || value < lo || value > hi) {
      std::ostringstream m;
      m << source_ << ": " << field << ": must be in [" << lo << ", " << hi << "], got " << value;
      error_ = m.str();
    }
  }
  void require(bool ok, const std::string& field, const std::string& reason) {
    if (error_.empty() && !ok) error_ = source_ + ": " + field + ": " + reason;
  }
  Status status() const { return error_.empty() ? Status::ok() : Status::invalid_argument(error_); }

 private:
  std::string source_;
  std::string error_;
};

void check_town(const Town& t, Checker& c) {
  c.range(t.blocks_x(), 1, 20, "town.blocks_x");
  c.range(t.blocks_y(), 1, 20, "town.blocks_y");
  c.range(t.block_size_m(), 30.0, 500.0, "town.block_size_m");
  c.range(t.lanes_per_direction(), 1, 4, "town.lanes_per_direction");
  c.range(t.lane_width_m(), 2.5, 5.0, "town.lane_width_m");
  c.range(t.sidewalk_width_m(), 0.5, 10.0, "town.sidewalk_width_m");
  c.range(t.lots_per_side(), 1, 6, "town.lots_per_side");
  c.range(t.building_fill(), 0.0, 1.0, "town.building_fill");
  c.range(t.building_height_min_m(), 2.0, 300.0, "town.building_height_min_m");
  c.range(t.building_height_max_m(), t.building_height_min_m(), 300.0, "town.building_height_max_m");
  c.range(t.building_setback_m(), 0.0, 20.0, "town.building_setback_m");
  const double street = 2 * (t.lanes_per_direction() * t.lane_width_m() + t.sidewalk_width_m());
  c.require(t.block_size_m() - street - 2 * t.building_setback_m() > 4.0, "town.block_size_m",
            "too small for its roads, sidewalks and setbacks");
  c.range(t.highway_length_m(), 100.0, 5000.0, "town.highway_length_m");
  c.range(t.ramp_length_m(), 30.0, 1000.0, "town.ramp_length_m");
  c.range(t.ramp_merge_x_m(), t.ramp_length_m(), t.highway_length_m() - 20.0, "town.ramp_merge_x_m");
}

void check_speeds(double lo, double hi, const std::string& group, Checker& c) {
  c.range(lo, 0.1, 40.0, group + ".speed_min_mps");
  c.range(hi, lo, 40.0, group + ".speed_max_mps");
}

void check_rig(const CameraRig& rig, Checker& c) {
  c.range(rig.image_width(), 16, 4096, "rig.image_width");
  c.range(rig.image_height(), 16, 4096, "rig.image_height");
  c.require(rig.camera_size() >= 1 && rig.camera_size() <= 12, "rig.camera", "needs 1 to 12 cameras");
  std::set<std::string> names;
  for (int i = 0; i < rig.camera_size(); ++i) {
    const CameraSpec& cam = rig.camera(i);
    const std::string field = "rig.camera[" + std::to_string(i) + "]";
    c.require(!cam.name().empty(), field + ".name", "must be set");
    c.require(names.insert(cam.name()).second, field + ".name", "duplicate camera name '" + cam.name() + "'");
    c.range(cam.fov_deg(), 10.0, 170.0, field + ".fov_deg");
    c.range(cam.pitch_down_deg(), -80.0, 80.0, field + ".pitch_down_deg");
    c.range(cam.yaw_deg(), -360.0, 360.0, field + ".yaw_deg");
    c.range(cam.z_m(), 0.2, 5.0, field + ".z_m");
    c.range(std::abs(cam.x_m()) + std::abs(cam.y_m()), 0.0, 10.0, field + ".x_m/y_m");
  }
}

void check_bev(const BevGrid& b, Checker& c) {
  c.range(b.rows(), 1, 1024, "bev.rows");
  c.range(b.cols(), 1, 1024, "bev.cols");
  c.range(b.range_m(), 1.0, 500.0, "bev.range_m");
  c.range(b.z_min_m(), -10.0, 10.0, "bev.z_min_m");
  c.range(b.z_max_m(), b.z_min_m() + 1.0, 20.0, "bev.z_max_m");
  c.range(b.n_ref(), 1, geometry::kMaxRefPoints, "bev.n_ref");
}

void fill_default_rig(CameraRig& rig) {
  if (rig.camera_size() > 0) return;
  const std::pair<const char*, double> cameras[] = {{"CAM_FRONT", 0},      {"CAM_FRONT_LEFT", 55},
                                                    {"CAM_FRONT_RIGHT", -55}, {"CAM_BACK", 180},
                                                    {"CAM_BACK_LEFT", 110},  {"CAM_BACK_RIGHT", -110}};
  for (const auto& [name, yaw] : cameras) {
    CameraSpec* cam = rig.add_camera();
    cam->set_name(name);
    cam->set_yaw_deg(yaw);
    cam->set_x_m(yaw == 180 ? -1.0 : 1.0);
  }
}

}  // namespace

Status validate_scenario(const Scenario& s, const std::string& source) {
  Checker c(source);
  c.require(!s.name().empty(), "name", "must not be empty");
  c.range(s.rate_hz(), 0.1, 100.0, "rate_hz");
  c.range(s.frames(), 1, 1000000, "frames");
  check_town(s.town(), c);
  c.range(s.connected().count(), 1, 64, "connected.count");
  check_speeds(s.connected().speed_min_mps(), s.connected().speed_max_mps(), "connected", c);
  c.require(s.connected().spawn_size() <= s.connected().count(), "connected.spawn",
            "has " + std::to_string(s.connected().spawn_size()) + " entries for " +
                std::to_string(s.connected().count()) + " connected vehicles");
  c.range(s.traffic().count(), 0, 1000, "traffic.count");
  check_speeds(s.traffic().speed_min_mps(), s.traffic().speed_max_mps(), "traffic", c);
  c.range(s.traffic().truck_fraction(), 0.0, 1.0, "traffic.truck_fraction");
  c.range(s.pedestrians().count(), 0, 2000, "pedestrians.count");
  check_speeds(s.pedestrians().speed_min_mps(), s.pedestrians().speed_max_mps(), "pedestrians", c);
  c.range(s.pedestrians().crossing_probability(), 0.0, 1.0, "pedestrians.crossing_probability");
  check_rig(s.rig(), c);
  check_bev(s.bev(), c);
  return c.status();
}

Result<Scenario> parse_scenario(const std::string& text, const std::string& source) {
  Scenario scenario;
  ErrorCollector errors(source);
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, &scenario)) {
    return Status::invalid_argument(errors.first().empty() ? source + ": cannot parse" : errors.first());
  }
  fill_default_rig(*scenario.mutable_rig());
  if (Status s = validate_scenario(scenario, source); !s.is_ok()) return s;
  return scenario;
}

Result<Scenario> load_scenario_file(const std::string& path) {
  auto text = read_config_file(path);
  if (!text.is_ok()) return text.status();
  return parse_scenario(*text, path);
}

uint64_t scenario_digest(const Scenario& full) {
  Scenario scenario = full;  // the clock does not change what peers compute
  scenario.clear_frames();
  scenario.clear_rate_hz();
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    scenario.SerializeToCodedStream(&coded);
  }
  uint64_t hash = 1469598103934665603ull;  // FNV-1a
  for (unsigned char byte : bytes) hash = (hash ^ byte) * 1099511628211ull;
  return hash;
}

geometry::BevGridSpec bev_grid_of(const Scenario& scenario) {
  const BevGrid& b = scenario.bev();
  geometry::BevGridSpec grid;
  grid.rows = b.rows();
  grid.cols = b.cols();
  grid.x_min = grid.y_min = -b.range_m();
  grid.x_max = grid.y_max = b.range_m();
  grid.z_min = b.z_min_m();
  grid.z_max = b.z_max_m();
  grid.n_ref = b.n_ref();
  return grid;
}

std::vector<geometry::PinholeCamera> camera_rig_of(const Scenario& scenario) {
  const CameraRig& rig = scenario.rig();
  std::vector<geometry::PinholeCamera> cameras;
  for (const CameraSpec& spec : rig.camera()) {
    geometry::PinholeCamera cam;
    cam.width = rig.image_width();
    cam.height = rig.image_height();
    cam.fx = cam.fy = geometry::focal_for_fov(spec.fov_deg() * kDegToRad, cam.width);
    cam.cx = 0.5 * cam.width;
    cam.cy = 0.5 * cam.height;
    cam.vehicle_T_camera = geometry::camera_mount({spec.x_m(), spec.y_m(), spec.z_m()}, spec.yaw_deg() * kDegToRad,
                                                  spec.pitch_down_deg() * kDegToRad);
    cameras.push_back(cam);
  }
  return cameras;
}

std::vector<std::string> camera_names_of(const Scenario& scenario) {
  std::vector<std::string> names;
  for (const CameraSpec& spec : scenario.rig().camera()) names.push_back(spec.name());
  return names;
}

std::vector<uint32_t> partners_of(const Scenario& scenario, uint32_t ego_id) {
  std::vector<uint32_t> partners;
  for (int k = 0; k < scenario.connected().count(); ++k) {
    if (static_cast<uint32_t>(k) != ego_id) partners.push_back(static_cast<uint32_t>(k));
  }
  return partners;
}

}  // namespace actformer::config
