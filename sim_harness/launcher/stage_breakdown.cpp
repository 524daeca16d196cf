#include "sim_harness/launcher/stage_breakdown.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "sim_harness/launcher/run_summary.h"

namespace actformer::launcher {

const std::vector<std::string>& stage_names() {
  static const std::vector<std::string> names = {
      "agent_render", "agent_backbone", "agent_pose_publish", "own_render", "own_backbone", "pose_wait",
      "selection",    "agent_queue",    "agent_serve",        "transfer",   "decode",       "fusion",
      "head",         "middleware",     "total"};
  return names;
}

namespace {

using Samples = std::map<std::string, std::vector<double>>;

void add_partner_stages(const config::PartnerOutcome& p, Samples& samples) {
  if (p.has_decode_ms()) samples["decode"].push_back(p.decode_ms());
  if (!p.has_agent_serve_ms()) return;
  samples["agent_render"].push_back(p.agent_render_ms());
  samples["agent_backbone"].push_back(p.agent_backbone_ms());
  samples["agent_pose_publish"].push_back(p.agent_pose_publish_ms());
  samples["agent_queue"].push_back(p.agent_queue_ms());
  samples["agent_serve"].push_back(p.agent_serve_ms());
  if (p.request_to_response_ms() >= 0) {
    samples["transfer"].push_back(std::max(0.0, p.request_to_response_ms() - p.agent_queue_ms() - p.agent_serve_ms()));
  }
}

}  // namespace

nlohmann::json stage_times(const std::vector<config::FrameRecord>& records) {
  Samples samples;
  for (const config::FrameRecord& r : records) {
    const config::Latency& l = r.latency();
    samples["own_render"].push_back(l.own_render_ms());
    samples["own_backbone"].push_back(l.own_backbone_ms());
    samples["pose_wait"].push_back(l.pose_wait_ms());
    samples["selection"].push_back(l.selection_ms());
    samples["fusion"].push_back(l.fusion_ms());
    samples["head"].push_back(l.head_ms());
    samples["middleware"].push_back(l.middleware_ms());
    samples["total"].push_back(l.total_ms());
    for (const config::PartnerOutcome& p : r.partners()) add_partner_stages(p, samples);
  }
  nlohmann::json out = nlohmann::json::object();
  for (const std::string& stage : stage_names()) {
    const std::vector<double>& v = samples[stage];
    if (v.empty()) continue;
    double sum = 0;
    for (double x : v) sum += x;
    out[stage] = {{"p50", quantile(v, 0.5)}, {"p99", quantile(v, 0.99)}, {"mean", sum / v.size()}, {"n", v.size()}};
  }
  return out;
}

std::string stage_table(const std::vector<nlohmann::json>& runs) {
  std::ostringstream out;
  char cell[64];
  out << "\nstage times, ms (p50 / p99)\n" << std::string(20, ' ');
  for (const nlohmann::json& r : runs) {
    std::snprintf(cell, sizeof cell, " %17s", (r.value("mode", "?") + "/" + std::to_string(r.value("n_cars", 0))).c_str());
    out << cell;
  }
  out << '\n';
  for (const std::string& stage : stage_names()) {
    std::snprintf(cell, sizeof cell, "%-20s", stage.c_str());
    out << cell;
    for (const nlohmann::json& r : runs) {
      const nlohmann::json* s = r.contains("stages_ms") && r["stages_ms"].contains(stage) ? &r["stages_ms"][stage] : nullptr;
      if (s) std::snprintf(cell, sizeof cell, " %8.2f/%8.2f", (*s)["p50"].get<double>(), (*s)["p99"].get<double>());
      else std::snprintf(cell, sizeof cell, " %17s", "-");
      out << cell;
    }
    out << '\n';
  }
  return out.str();
}

std::string stage_csv(const std::vector<nlohmann::json>& runs) {
  std::ostringstream csv;
  csv << "mode,n_cars,stage,p50,p99,mean\n";
  for (const nlohmann::json& r : runs) {
    if (!r.contains("stages_ms")) continue;
    for (const std::string& stage : stage_names()) {
      if (!r["stages_ms"].contains(stage)) continue;
      const nlohmann::json& s = r["stages_ms"][stage];
      csv << r.value("mode", "") << ',' << r.value("n_cars", 0) << ',' << stage << ',' << s["p50"] << ',' << s["p99"] << ','
          << s["mean"] << '\n';
    }
  }
  return csv.str();
}

}  // namespace actformer::launcher
