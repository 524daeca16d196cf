#include "sim_harness/launcher/recording_merge.h"

#include <filesystem>

#include <spdlog/spdlog.h>

#include "common/pubsub/messages.h"
#include "recording/mcap/mcap_merge.h"
#include "sim_harness/launcher/vehicle_roles.h"

namespace actformer::launcher {
namespace fs = std::filesystem;

std::string agent_mcap_path(const std::string& run_dir, uint32_t agent_id) {
  return run_dir + "/" + pubsub::agent_node_name(agent_id) + ".mcap";
}

std::vector<std::string> recording_format_args(const std::vector<std::string>& ego_args) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < ego_args.size(); ++i) {
    for (const char* flag : {"--record-image-width", "--record-jpeg-quality", "--mcap-chunk-kb"}) {
      const std::string& a = ego_args[i];
      if (a == flag && i + 1 < ego_args.size()) {
        out.insert(out.end(), {a, ego_args[i + 1]});
      } else if (a.rfind(std::string(flag) + "=", 0) == 0) {
        out.push_back(a);
      }
    }
  }
  return out;
}

nlohmann::json merge_run_recordings(const RunSpec& spec) {
  std::vector<uint32_t> partners;
  for (const VehicleRole& v : vehicle_roles(spec.scenario.connected().count(), spec.egos, spec.mode)) {
    if (v.agent) partners.push_back(v.id);
  }
  nlohmann::json per_ego = nlohmann::json::object();
  int errors = 0;
  for (uint32_t ego : spec.egos) {
    const std::string file = ego_output_dir(spec.out_dir, ego) + "/run.mcap";
    nlohmann::json entry = {{"file", file}, {"merged", nlohmann::json::array()}, {"missing", nlohmann::json::array()}};
    std::vector<std::string> inputs = {file};
    for (uint32_t k : partners) {
      if (k == ego) continue;
      const std::string path = agent_mcap_path(spec.out_dir, k);
      const bool there = fs::exists(path);
      (there ? entry["merged"] : entry["missing"]).push_back(pubsub::agent_node_name(k));
      if (there) inputs.push_back(path);
    }
    if (inputs.size() > 1) {
      auto merged = recording::merge_mcap_files(inputs, file);
      if (merged.is_ok()) {
        entry.update({{"bytes", merged->bytes}, {"messages", merged->messages}, {"channels", merged->channels}, {"truncated", merged->truncated}});
        spdlog::info("recording: {}: {} partners merged, {} messages, {:.1f} MB", file, inputs.size() - 1, merged->messages, merged->bytes / 1e6);
      } else {
        ++errors;
        entry["error"] = merged.status().message();
        spdlog::error("recording: partners not merged into {}: {}", file, merged.status().message());
      }
    }
    if (!entry["missing"].empty()) spdlog::warn("recording: {}: no recording of {}", file, entry["missing"].dump());
    per_ego[pubsub::ego_node_name(ego)] = std::move(entry);
  }
  if (errors == 0) {
    std::error_code ignored;
    for (uint32_t k : partners) fs::remove(agent_mcap_path(spec.out_dir, k), ignored);
  }
  return {{"per_ego", per_ego}, {"errors", errors}};
}

}  // namespace actformer::launcher
