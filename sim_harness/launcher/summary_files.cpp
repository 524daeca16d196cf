#include "sim_harness/launcher/summary_files.h"

#include <algorithm>
#include <fstream>
#include <optional>

#include "common/config/record_io.h"
#include "common/pubsub/messages.h"
#include "sim_harness/launcher/run_summary.h"
#include "sim_harness/launcher/stage_breakdown.h"
#include "sim_harness/launcher/vehicle_roles.h"

namespace actformer::launcher {
namespace {

Result<nlohmann::json> read_stats(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nlohmann::json::object();  // an ego killed on purpose leaves none
  nlohmann::json stats = nlohmann::json::parse(in, nullptr, false);
  if (stats.is_discarded()) return Status::io(path + ": not JSON");
  return stats;
}

nlohmann::json ego_entry(uint32_t ego_id, const nlohmann::json& s) {
  const nlohmann::json& bytes = s["bytes_per_frame"];
  return {{"ego_id", ego_id},
          {"ap50", s["ap50"]},
          {"ap70", s["ap70"]},
          {"frames_complete", s["frames_complete"]},
          {"frames_recorded", s["frames_recorded"]},
          {"n_ori_per_frame", s["n_ori_per_frame"]},
          {"n_act_per_frame", s["n_act_per_frame"]},
          {"bytes_in_per_frame", bytes["pose"].get<double>() + bytes["response"].get<double>()},
          {"bytes_out_per_frame", bytes["request"]},
          {"bytes_total_per_frame", bytes["total"]},
          {"latency_ms", s["latency_ms"]},
          {"partner_outcomes", s["partner_outcomes"]}};
}

nlohmann::json mean_of(const std::vector<nlohmann::json>& entries) {
  nlohmann::json mean;
  for (const char* key : {"ap50", "ap70", "n_ori_per_frame", "n_act_per_frame", "bytes_in_per_frame", "bytes_out_per_frame", "bytes_total_per_frame"}) {
    double sum = 0;
    for (const nlohmann::json& e : entries) sum += e[key].get<double>();
    mean[key] = sum / static_cast<double>(entries.size());
  }
  for (const char* q : {"p50", "p99"}) {
    double sum = 0;
    for (const nlohmann::json& e : entries) sum += e["latency_ms"][q].get<double>();
    mean["latency_ms"][q] = sum / static_cast<double>(entries.size());
  }
  mean["egos"] = entries.size();
  return mean;
}

// Per agent that wrote --agent-stats: what each ego got from it.
nlohmann::json agents_serving(const RunSpec& spec) {
  nlohmann::json agents = nlohmann::json::object();
  for (const VehicleRole& v : vehicle_roles(spec.scenario.connected().count(), spec.egos, spec.mode)) {
    if (!v.agent) continue;
    const std::string name = pubsub::agent_node_name(v.id);
    auto stats = read_stats(spec.out_dir + "/" + name + "_stats.json");
    if (stats.is_ok() && stats->contains("per_ego")) agents[name] = (*stats)["per_ego"];
  }
  return agents;
}

}  // namespace

Result<nlohmann::json> write_run_summary(const RunSpec& spec, const nlohmann::json& extra) {
  std::optional<nlohmann::json> top;
  std::vector<nlohmann::json> per_ego, graded;
  std::vector<config::FrameRecord> all_records;
  double all_bytes = 0;
  std::vector<uint32_t> egos = spec.egos;
  std::sort(egos.begin(), egos.end());
  for (uint32_t ego : egos) {
    const std::string dir = ego_output_dir(spec.out_dir, ego);
    auto records = config::read_records(dir + "/records.pb");
    auto stats = records.is_ok() ? read_stats(dir + "/ego_stats.json") : records.status();
    if (!stats.is_ok()) {
      per_ego.push_back({{"ego_id", ego}, {"error", stats.status().message()}});
      continue;
    }
    const nlohmann::json s = summarize(*records, *stats, spec.scenario.frames());
    if (!top) top = s;
    per_ego.push_back(ego_entry(ego, s));
    graded.push_back(per_ego.back());
    all_bytes += s["bytes_per_frame"]["total"].get<double>();
    all_records.insert(all_records.end(), records->begin(), records->end());
  }
  if (!top) return Status::io("no ego of " + spec.out_dir + " left its records: " + per_ego.front().dump());
  nlohmann::json summary = *top;
  summary["per_ego"] = per_ego;
  summary["egos_mean"] = mean_of(graded);
  summary["egos_worst_ap50"] =
      std::min_element(graded.begin(), graded.end(), [](const nlohmann::json& a, const nlohmann::json& b) { return a["ap50"] < b["ap50"]; })
          ->at("ap50");
  summary["all_egos"] = {{"bytes_per_frame", all_bytes}, {"stages_ms", stage_times(all_records)}};
  summary["agents"] = agents_serving(spec);
  summary.update(extra);
  std::ofstream(spec.out_dir + "/summary.json") << summary.dump(2) << "\n";
  return summary;
}

}  // namespace actformer::launcher
