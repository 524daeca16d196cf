#include "sim_harness/launcher/run_summary.h"

#include "common/config/vocabulary.h"
#include "sim_harness/launcher/fault_report.h"
#include "sim_harness/launcher/stage_breakdown.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace actformer::launcher {

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t rank = static_cast<std::size_t>(std::ceil(q * values.size()));
  return values[std::clamp<std::size_t>(rank, 1, values.size()) - 1];
}

nlohmann::json summarize(const std::vector<config::FrameRecord>& records, const nlohmann::json& ego_stats, int planned_frames) {
  double pose = 0, request = 0, response = 0, n_ori = 0, n_act = 0;
  int complete = 0;
  std::vector<double> latency;
  std::map<std::string, int> outcomes;
  for (const config::FrameRecord& r : records) {
    for (const config::TopicBytes& b : r.bytes()) {
      const double bytes = static_cast<double>(b.payload_bytes() + b.overhead_bytes());
      if (b.topic() == "AgentPose" && !b.outgoing()) pose += bytes;
      if (b.topic().rfind("QueryRequest", 0) == 0 && b.outgoing()) request += bytes;
      if (b.topic().rfind("FeatureResponse", 0) == 0 && !b.outgoing()) response += bytes;
    }
    for (const config::PartnerOutcome& p : r.partners()) ++outcomes[config::outcome_label(p)];
    complete += frame_complete(r);
    n_ori += static_cast<double>(r.n_ori());
    n_act += static_cast<double>(r.n_act());
    latency.push_back(r.latency().total_ms());
  }
  const double n = std::max<std::size_t>(1, records.size());
  nlohmann::json s;
  s["mode"] = ego_stats.value("mode", records.empty() ? "" : config::name_of(config::run_mode_of(records.front())));
  s["n_cars"] = records.empty() ? 0 : records.front().n_cars();
  s["frames"] = planned_frames;
  s["frames_recorded"] = records.size();
  s["frames_complete"] = complete;
  for (const char* key : {"ap50", "ap70", "ap50_visible", "ap70_visible", "ap50_pedestrian", "gt_vehicles", "gt_vehicles_visible"}) {
    s[key] = ego_stats.value(key, 0.0);
  }
  s["n_ori_per_frame"] = n_ori / n;
  s["n_act_per_frame"] = n_act / n;
  s["bytes_per_frame"] = {{"pose", pose / n}, {"request", request / n}, {"response", response / n},
                          {"total", (pose + request + response) / n}};
  s["latency_ms"] = {{"p50", quantile(latency, 0.5)}, {"p99", quantile(latency, 0.99)}};
  s["partner_outcomes"] = outcomes;  // per frame and partner
  s["pose_rejections"] = ego_stats.value("pose_rejections", nlohmann::json::object());  // per pose
  s["stages_ms"] = stage_times(records);
  return s;
}

}  // namespace actformer::launcher
