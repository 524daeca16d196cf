#include "datasets/json_fields.h"

#include <cmath>

namespace actformer::datasets {

JsonFields::JsonFields(const nlohmann::json& object, std::string where) : object_(object), where_(std::move(where)) {
  if (!object_.is_object()) fail("", "must be a JSON object");
}

void JsonFields::fail(const std::string& field, const std::string& problem) {
  if (!status_.is_ok()) return;
  status_ = Status::invalid_argument(where_ + (field.empty() ? "" : ": field '" + field + "'") + ": " + problem);
}

bool JsonFields::has(const char* field) const { return object_.is_object() && object_.contains(field); }

const nlohmann::json* JsonFields::find(const char* field) {
  if (!object_.is_object()) return nullptr;
  const auto it = object_.find(field);
  if (it == object_.end()) {
    fail(field, "missing");
    return nullptr;
  }
  return &*it;
}

std::string JsonFields::string(const char* field) {
  const nlohmann::json* value = find(field);
  if (value == nullptr) return {};
  if (!value->is_string()) {
    fail(field, "must be a string");
    return {};
  }
  return value->get_ref<const std::string&>();
}

int64_t JsonFields::integer(const char* field) {
  const nlohmann::json* value = find(field);
  if (value == nullptr) return 0;
  if (value->is_number_integer()) return value->get<int64_t>();
  if (value->is_number_unsigned() && value->get<uint64_t>() <= static_cast<uint64_t>(INT64_MAX)) return static_cast<int64_t>(value->get<uint64_t>());
  fail(field, "must be an integer");
  return 0;
}

bool JsonFields::boolean(const char* field) {
  const nlohmann::json* value = find(field);
  if (value == nullptr) return false;
  if (!value->is_boolean()) {
    fail(field, "must be true or false");
    return false;
  }
  return value->get<bool>();
}

std::vector<double> JsonFields::number_list(const char* field, std::size_t count) {
  const nlohmann::json* value = find(field);
  if (value == nullptr) return {};
  if (!value->is_array() || value->size() != count) {
    fail(field, "must be a list of " + std::to_string(count) + " numbers");
    return {};
  }
  std::vector<double> out;
  for (const nlohmann::json& item : *value) {
    if (!item.is_number()) {
      fail(field, "must be a list of " + std::to_string(count) + " numbers");
      return {};
    }
    const double v = item.get<double>();
    if (!std::isfinite(v)) {
      fail(field, "entry " + std::to_string(out.size()) + " is not finite (NaN or infinite)");
      return {};
    }
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> JsonFields::strings(const char* field) {
  const nlohmann::json* value = find(field);
  if (value == nullptr) return {};
  std::vector<std::string> out;
  if (value->is_array()) {
    for (const nlohmann::json& item : *value) {
      if (!item.is_string()) break;
      out.push_back(item.get<std::string>());
    }
    if (out.size() == value->size()) return out;
  }
  fail(field, "must be a list of strings");
  return {};
}

Eigen::Matrix3d JsonFields::matrix3(const char* field, bool& present) {
  present = false;
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  const nlohmann::json* value = find(field);
  if (value == nullptr) return m;
  if (value->is_array() && value->empty()) return m;
  if (!value->is_array() || value->size() != 3) {
    fail(field, "must be a 3 x 3 matrix (three rows of three numbers) or []");
    return m;
  }
  for (int r = 0; r < 3; ++r) {
    const nlohmann::json& row = (*value)[static_cast<std::size_t>(r)];
    if (!row.is_array() || row.size() != 3) {
      fail(field, "must be a 3 x 3 matrix (three rows of three numbers) or []");
      return m;
    }
    for (int c = 0; c < 3; ++c) {
      const nlohmann::json& item = row[static_cast<std::size_t>(c)];
      if (!item.is_number() || !std::isfinite(item.get<double>())) {
        fail(field, "entry (" + std::to_string(r) + ", " + std::to_string(c) + ") is not a finite number");
        return m;
      }
      m(r, c) = item.get<double>();
    }
  }
  present = true;
  return m;
}

Result<nlohmann::json> parse_json_table(const std::string& text, const std::string& file) {
  nlohmann::json table;
  try {
    table = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // e.what() has the line, the column and the text last read (the field at fault).
    return Status::invalid_argument(file + ": not valid JSON (NaN and infinity are not JSON numbers): " + e.what());
  }
  if (!table.is_array()) return Status::invalid_argument(file + ": must be a JSON list of rows");
  return table;
}

}  // namespace actformer::datasets
