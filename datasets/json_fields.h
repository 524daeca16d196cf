#pragma once
// Reading typed fields of one JSON object (a row of a nuScenes table) without
// throwing: each getter returns the field's value, or a neutral value and
// records the first problem ("<where>: field 'ego_pose_token': missing"),
// which status() then reports. `where` names the file and the row.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "common/core/status.h"

namespace actformer::datasets {

class JsonFields {
 public:
  JsonFields(const nlohmann::json& object, std::string where);

  std::string string(const char* field);
  int64_t integer(const char* field);
  bool boolean(const char* field);
  // A list of finite numbers of exactly N entries.
  template <std::size_t N>
  std::array<double, N> numbers(const char* field) {
    std::array<double, N> out{};
    const std::vector<double> values = number_list(field, N);
    for (std::size_t i = 0; i < values.size() && i < N; ++i) out[i] = values[i];
    return out;
  }
  std::vector<std::string> strings(const char* field);
  // A 3 x 3 matrix as a list of three rows; `present` is false (and nothing
  // recorded) when the field is an empty list, as nuScenes writes for non-cameras.
  Eigen::Matrix3d matrix3(const char* field, bool& present);
  bool has(const char* field) const;

  // Records `problem` about `field` unless a problem is recorded already.
  void fail(const std::string& field, const std::string& problem);
  const Status& status() const { return status_; }
  bool ok() const { return status_.is_ok(); }
  const std::string& where() const { return where_; }

 private:
  const nlohmann::json* find(const char* field);
  std::vector<double> number_list(const char* field, std::size_t count);

  const nlohmann::json& object_;
  std::string where_;
  Status status_;
};

// A table file's text parsed as a JSON list of objects; errors name `file`,
// and for text that is not JSON (NaN, 1e999, ...) the line, column and text read.
Result<nlohmann::json> parse_json_table(const std::string& text, const std::string& file);

}  // namespace actformer::datasets
