#include "sim_harness/launcher/run_folder.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/config/vocabulary.h"
#include "common/core/whole_file.h"

namespace actformer::launcher {
namespace {

nlohmann::json to_json(const RunFolder& run) {
  nlohmann::json j = {{"cars", run.cars}, {"mode", config::name_of(run.mode)}, {"folder", run_folder_name(run)}};
  if (run.eps) j["eps"] = *run.eps;
  return j;
}

Result<nlohmann::json> read_index(const std::string& out) {
  const std::string path = out + "/runs.json";
  if (!std::filesystem::exists(path)) return nlohmann::json{{"runs", nlohmann::json::array()}};
  std::ifstream in(path);
  nlohmann::json index = nlohmann::json::parse(in, nullptr, false);
  if (index.is_discarded() || !index.contains("runs") || !index["runs"].is_array()) return Status::io(path + ": not a run index");
  return index;
}

}  // namespace

std::string run_folder_name(const RunFolder& run) {
  if (run.eps) {
    char text[32];
    std::snprintf(text, sizeof text, "eps_%g", *run.eps);
    return text;
  }
  return std::to_string(run.cars) + "cars_" + config::name_of(run.mode);
}

std::optional<RunFolder> parse_run_folder_name(const std::string& name) {
  const std::size_t at = name.find("cars_");
  if (at == 0 || at == std::string::npos || name.find_first_not_of("0123456789") != at) return std::nullopt;
  auto mode = config::parse_run_mode(name.substr(at + 5));
  if (!mode.is_ok() || at > 4) return std::nullopt;
  return RunFolder{std::stoi(name.substr(0, at)), *mode, std::nullopt};
}

Status add_to_run_index(const std::string& out, const RunFolder& run) {
  auto index = read_index(out);
  if (!index.is_ok()) return index.status();
  (*index)["runs"].push_back(to_json(run));
  return write_whole_file(out + "/runs.json", index->dump(2) + "\n");
}

Result<std::vector<RunFolder>> read_run_index(const std::string& out) {
  auto index = read_index(out);
  if (!index.is_ok()) return index.status();
  std::vector<RunFolder> runs;
  for (const nlohmann::json& entry : (*index)["runs"]) {
    auto mode = config::parse_run_mode(entry.value("mode", ""));
    if (!mode.is_ok() || !entry.contains("cars")) return Status::io(out + "/runs.json: bad entry " + entry.dump());
    RunFolder run{entry["cars"].get<int>(), *mode, std::nullopt};
    if (entry.contains("eps")) run.eps = entry["eps"].get<double>();
    runs.push_back(run);
  }
  return runs;
}

}  // namespace actformer::launcher
