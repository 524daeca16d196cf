#include "datasets/nuscenes_tables.h"

#include <set>

#include "datasets/json_fields.h"
#include "datasets/nuscenes_math.h"

namespace actformer::datasets {
namespace {

using TokenIndex = std::unordered_map<std::string, std::size_t>;

class TableParser {
 public:
  TableParser(const TableReader& read, std::string folder) : read_(read), folder_(std::move(folder)) {}

  std::string file(const std::string& table) const { return folder_ + "/" + table + ".json"; }

  // Calls row(fields) for every row of `table`, then records its tokens in `index`.
  template <class RowFn>
  Status each_row(const std::string& table, TokenIndex* index, RowFn&& row) {
    auto text = read_(table);
    if (!text.is_ok()) {
      if (text.status().code() == ErrorCode::kNotFound) return Status::not_found(file(table) + ": missing table '" + table + "'");
      return text.status();
    }
    auto rows = parse_json_table(*text, file(table));
    if (!rows.is_ok()) return rows.status();
    std::set<std::string> tokens;
    for (std::size_t i = 0; i < rows->size(); ++i) {
      JsonFields fields((*rows)[i], file(table) + ": row " + std::to_string(i));
      const std::string token = fields.string("token");
      if (fields.ok() && !tokens.insert(token).second) fields.fail("token", "'" + token + "' appears twice");
      if (fields.ok()) row(fields, token);
      if (!fields.ok()) return fields.status();
      if (index != nullptr) index->emplace(token, index->size());
    }
    tokens_[table] = std::move(tokens);
    return Status::ok();
  }

  // Ok iff `token` names a row of `table` (empty allowed when `optional`).
  void refer(JsonFields& fields, const char* field, const std::string& token, const std::string& table, bool optional = false) const {
    if (optional && token.empty()) return;
    const auto it = tokens_.find(table);
    if (it == tokens_.end() || it->second.count(token) == 0) {
      fields.fail(field, "dangling token: no " + table + " has token '" + token + "'");
    }
  }

 private:
  const TableReader& read_;
  std::string folder_;
  std::unordered_map<std::string, std::set<std::string>> tokens_;
};

Eigen::Vector3d vec3(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

// translation + rotation (w, x, y, z) of a row as a pose.
geometry::Mat4 row_pose(JsonFields& fields) {
  const Eigen::Vector3d translation = vec3(fields.numbers<3>("translation"));
  const std::array<double, 4> wxyz = fields.numbers<4>("rotation");
  if (!fields.ok()) return geometry::Mat4::Identity();
  auto rotation = rotation_of_wxyz(wxyz, "rotation");
  if (!rotation.is_ok()) {
    fields.fail("rotation", rotation.status().message().substr(std::string("rotation: ").size()));
    return geometry::Mat4::Identity();
  }
  return pose_of(translation, *rotation);
}

}  // namespace

const std::vector<std::string>& nuscenes_table_names() {
  static const std::vector<std::string> kNames = {"log",         "map",      "category", "attribute", "visibility", "sensor",
                                                  "calibrated_sensor", "ego_pose", "instance", "scene", "sample", "sample_data",
                                                  "sample_annotation"};
  return kNames;
}

Result<NuscenesTables> NuscenesTables::parse(const TableReader& read, const std::string& folder) {
  NuscenesTables t;
  TableParser p(read, folder);
  Status s = p.each_row("log", nullptr, [](JsonFields&, const std::string&) {});
  if (s.is_ok()) {
    s = p.each_row("map", nullptr, [&](JsonFields& f, const std::string&) {
      if (!f.has("log_tokens")) return f.fail("log_tokens", "missing (the devkit needs it to tie maps to logs)");
      for (const std::string& log : f.strings("log_tokens")) p.refer(f, "log_tokens", log, "log");
    });
  }
  if (s.is_ok()) {
    s = p.each_row("category", &t.category_by_token, [&](JsonFields& f, const std::string& token) {
      t.categories.push_back({token, f.string("name")});
    });
  }
  if (s.is_ok()) s = p.each_row("attribute", nullptr, [](JsonFields&, const std::string&) {});
  if (s.is_ok()) s = p.each_row("visibility", nullptr, [](JsonFields&, const std::string&) {});
  if (s.is_ok()) {
    s = p.each_row("sensor", &t.sensor_by_token, [&](JsonFields& f, const std::string& token) {
      t.sensors.push_back({token, f.string("channel"), f.string("modality")});
    });
  }
  if (s.is_ok()) {
    s = p.each_row("calibrated_sensor", &t.calibrated_by_token, [&](JsonFields& f, const std::string& token) {
      NuscenesCalibratedSensor c{token, f.string("sensor_token")};
      p.refer(f, "sensor_token", c.sensor_token, "sensor");
      c.ego_T_sensor = row_pose(f);
      c.intrinsic = f.matrix3("camera_intrinsic", c.has_intrinsic);
      t.calibrated_sensors.push_back(std::move(c));
    });
  }
  if (s.is_ok()) {
    s = p.each_row("ego_pose", &t.ego_pose_by_token, [&](JsonFields& f, const std::string& token) {
      t.ego_poses.push_back({token, row_pose(f)});
    });
  }
  if (s.is_ok()) {
    s = p.each_row("instance", &t.instance_by_token, [&](JsonFields& f, const std::string& token) {
      NuscenesInstance i{token, f.string("category_token")};
      p.refer(f, "category_token", i.category_token, "category");
      t.instances.push_back(std::move(i));
    });
  }
  // Scenes refer to samples and samples to scenes: read the scene rows, then
  // check their sample tokens once the samples are known.
  if (s.is_ok()) {
    s = p.each_row("scene", nullptr, [&](JsonFields& f, const std::string& token) {
      NuscenesScene scene{token, f.string("name"), f.string("log_token"), f.string("first_sample_token"), f.integer("nbr_samples")};
      p.refer(f, "log_token", scene.log_token, "log");
      t.scenes.push_back(std::move(scene));
    });
  }
  if (s.is_ok()) {
    s = p.each_row("sample", &t.sample_by_token, [&](JsonFields& f, const std::string& token) {
      NuscenesSample sample{token, f.string("scene_token"), f.string("prev"), f.string("next"), f.integer("timestamp")};
      p.refer(f, "scene_token", sample.scene_token, "scene");
      t.samples.push_back(std::move(sample));
    });
  }
  if (s.is_ok()) {
    for (std::size_t i = 0; i < t.scenes.size() && s.is_ok(); ++i) {
      if (t.sample_by_token.count(t.scenes[i].first_sample_token) == 0) {
        s = Status::invalid_argument(p.file("scene") + ": row " + std::to_string(i) + ": field 'first_sample_token': dangling token: no sample has token '" +
                                     t.scenes[i].first_sample_token + "'");
      }
    }
    for (std::size_t i = 0; i < t.samples.size() && s.is_ok(); ++i) {
      for (const auto& [field, token] : {std::pair{"prev", t.samples[i].prev}, std::pair{"next", t.samples[i].next}}) {
        if (!token.empty() && t.sample_by_token.count(token) == 0 && s.is_ok()) {
          s = Status::invalid_argument(p.file("sample") + ": row " + std::to_string(i) + ": field '" + field +
                                       "': dangling token: no sample has token '" + token + "'");
        }
      }
    }
  }
  if (s.is_ok()) {
    s = p.each_row("sample_data", nullptr, [&](JsonFields& f, const std::string& token) {
      NuscenesSampleData d{token, f.string("sample_token"), f.string("ego_pose_token"), f.string("calibrated_sensor_token"),
                           f.string("filename"), f.string("fileformat")};
      d.width = f.integer("width");
      d.height = f.integer("height");
      d.timestamp = f.integer("timestamp");
      d.is_key_frame = f.boolean("is_key_frame");
      p.refer(f, "sample_token", d.sample_token, "sample");
      p.refer(f, "ego_pose_token", d.ego_pose_token, "ego_pose");
      p.refer(f, "calibrated_sensor_token", d.calibrated_sensor_token, "calibrated_sensor");
      t.sample_data.push_back(std::move(d));
    });
  }
  if (s.is_ok()) {
    s = p.each_row("sample_annotation", nullptr, [&](JsonFields& f, const std::string& token) {
      NuscenesAnnotation a{token, f.string("sample_token"), f.string("instance_token")};
      p.refer(f, "sample_token", a.sample_token, "sample");
      p.refer(f, "instance_token", a.instance_token, "instance");
      if (f.has("visibility_token")) p.refer(f, "visibility_token", f.string("visibility_token"), "visibility", true);
      if (f.has("attribute_tokens")) {
        for (const std::string& attribute : f.strings("attribute_tokens")) p.refer(f, "attribute_tokens", attribute, "attribute");
      }
      const geometry::Mat4 pose = row_pose(f);
      a.translation = pose.topRightCorner<3, 1>();
      a.rotation = pose.topLeftCorner<3, 3>();
      a.size_wlh = vec3(f.numbers<3>("size"));
      if (f.ok() && (a.size_wlh.array() <= 0).any()) f.fail("size", "must be positive (width, length, height)");
      t.annotations.push_back(std::move(a));
    });
  }
  if (!s.is_ok()) return s;
  return t;
}

}  // namespace actformer::datasets
