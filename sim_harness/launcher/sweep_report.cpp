#include "sim_harness/launcher/sweep_report.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "common/config/vocabulary.h"
#include "sim_harness/launcher/run_folder.h"
#include "sim_harness/launcher/stage_breakdown.h"

namespace actformer::launcher {
namespace {

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

std::string human_bytes(double bytes) {
  if (bytes >= 1e6) return format("%.2f MB", bytes / 1e6);
  if (bytes >= 1e3) return format("%.1f kB", bytes / 1e3);
  return format("%.0f B", bytes);
}

// The modes in their enum's order (single, all_hit, active, feature_map); unknown ones last.
int mode_rank(const std::string& mode) {
  auto parsed = config::parse_run_mode(mode);
  return parsed.is_ok() ? static_cast<int>(*parsed) : 1000;
}

}  // namespace

namespace {

Result<nlohmann::json> read_summary(const std::filesystem::path& path) {
  std::ifstream in(path);
  nlohmann::json run = nlohmann::json::parse(in, nullptr, false);
  if (run.is_discarded() || !run.contains("mode") || !run.contains("n_cars")) return Status::io(path.string() + ": not a run summary");
  return run;
}

// The folders holding a summary: those runs.json lists, or (folders written
// before the index) every sub-folder with a summary.json.
Result<std::vector<std::filesystem::path>> run_folders(const std::string& dir) {
  std::vector<std::filesystem::path> folders;
  if (std::filesystem::exists(dir + "/runs.json")) {
    auto index = read_run_index(dir);
    if (!index.is_ok()) return index.status();
    for (const RunFolder& run : *index) {
      if (!run.eps) folders.push_back(std::filesystem::path(dir) / run_folder_name(run));
    }
    return folders;
  }
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    if (entry.is_directory() && std::filesystem::exists(entry.path() / "summary.json")) folders.push_back(entry.path());
  }
  if (error) return Status::io(dir + ": " + error.message());
  return folders;
}

// The row under a run of several egos: their mean (AP, queries, bytes in
// as the response column, out as the request column, latency) and the worst AP.
std::string egos_mean_row(const nlohmann::json& r) {
  const nlohmann::json& m = r["egos_mean"];
  char line[512];
  std::snprintf(line, sizeof line, "  %-10s %4zu %7s %7.3f %7.3f %8.0f %8.0f %11s %11s %11s %8.1f %8.1f   worst AP@0.5 %.3f\n", "ego mean",
                r["per_ego"].size(), "", m["ap50"].get<double>(), m["ap70"].get<double>(), m["n_ori_per_frame"].get<double>(),
                m["n_act_per_frame"].get<double>(), human_bytes(m["bytes_out_per_frame"]).c_str(), human_bytes(m["bytes_in_per_frame"]).c_str(),
                human_bytes(m["bytes_total_per_frame"]).c_str(), m["latency_ms"]["p50"].get<double>(), m["latency_ms"]["p99"].get<double>(),
                r["egos_worst_ap50"].get<double>());
  return line;
}

}  // namespace

Result<std::vector<nlohmann::json>> read_run_summaries(const std::string& dir) {
  auto folders = run_folders(dir);
  if (!folders.is_ok()) return folders.status();
  std::vector<nlohmann::json> runs;
  for (const std::filesystem::path& folder : *folders) {
    auto run = read_summary(folder / "summary.json");
    if (!run.is_ok()) return run.status();
    runs.push_back(std::move(run).value());
  }
  std::sort(runs.begin(), runs.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return std::make_pair(a["n_cars"].get<int>(), mode_rank(a["mode"].get<std::string>())) <
           std::make_pair(b["n_cars"].get<int>(), mode_rank(b["mode"].get<std::string>()));
  });
  return runs;
}

std::string summary_table(const std::vector<nlohmann::json>& runs) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "\n%-12s %4s %7s %7s %7s %8s %8s %11s %11s %11s %8s %8s\n", "mode", "cars", "frames", "AP@0.5",
                "AP@0.7", "N_ori", "N_act", "request/f", "response/f", "total/f", "p50 ms", "p99 ms");
  out += line;
  for (const nlohmann::json& r : runs) {
    std::snprintf(line, sizeof line, "%-12s %4d %3d/%-3d %7.3f %7.3f %8.0f %8.0f %11s %11s %11s %8.1f %8.1f\n",
                  r["mode"].get<std::string>().c_str(), r["n_cars"].get<int>(), r["frames_complete"].get<int>(), r["frames"].get<int>(),
                  r["ap50"].get<double>(), r["ap70"].get<double>(), r["n_ori_per_frame"].get<double>(), r["n_act_per_frame"].get<double>(),
                  human_bytes(r["bytes_per_frame"]["request"]).c_str(), human_bytes(r["bytes_per_frame"]["response"]).c_str(),
                  human_bytes(r["bytes_per_frame"]["total"]).c_str(), r["latency_ms"]["p50"].get<double>(),
                  r["latency_ms"]["p99"].get<double>());
    out += line;
    if (r.contains("per_ego") && r["per_ego"].size() > 1) out += egos_mean_row(r);
  }
  return out + stage_table(runs);
}

void write_reports(const std::string& out_dir, const std::vector<nlohmann::json>& runs) {
  std::filesystem::create_directories(out_dir);
  nlohmann::json top = nlohmann::json::object();
  for (const nlohmann::json& r : runs) {
    if (r["mode"] == config::name_of(config::MODE_ACTIVE)) top = r;
  }
  if (top.empty() && !runs.empty()) top = runs.back();
  top["runs"] = runs;
  std::ofstream(out_dir + "/summary.json") << top.dump(2) << "\n";

  std::ofstream csv(out_dir + "/sweep.csv");
  csv << "mode,n_cars,frames,frames_complete,ap50,ap70,ap50_visible,ap70_visible,n_ori,n_act,bytes_pose,bytes_request,"
         "bytes_response,bytes_total,latency_p50_ms,latency_p99_ms\n";
  for (const nlohmann::json& r : runs) {
    csv << r["mode"].get<std::string>() << ',' << r["n_cars"] << ',' << r["frames"] << ',' << r["frames_complete"] << ','
        << r["ap50"] << ',' << r["ap70"] << ',' << r["ap50_visible"] << ',' << r["ap70_visible"] << ',' << r["n_ori_per_frame"] << ','
        << r["n_act_per_frame"] << ',' << r["bytes_per_frame"]["pose"] << ',' << r["bytes_per_frame"]["request"] << ','
        << r["bytes_per_frame"]["response"] << ',' << r["bytes_per_frame"]["total"] << ',' << r["latency_ms"]["p50"] << ','
        << r["latency_ms"]["p99"] << '\n';
  }

  std::ofstream(out_dir + "/stages.csv") << stage_csv(runs);

  std::map<std::string, std::map<int, const nlohmann::json*>> by_mode;
  std::set<int> cars;
  for (const nlohmann::json& r : runs) {
    by_mode[r["mode"].get<std::string>()][r["n_cars"].get<int>()] = &r;
    cars.insert(r["n_cars"].get<int>());
  }
  // One row per mode, one column per car count; `cell` formats one run.
  auto mode_by_cars = [&](std::ostream& md, const std::string& title, auto cell) {
    md << "## " << title << "\n\n| mode |";
    for (int n : cars) md << " N_car=" << n << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < cars.size(); ++i) md << "---|";
    md << "\n";
    for (const auto& [mode, runs_by_cars] : by_mode) {
      md << "| " << mode << " |";
      for (int n : cars) {
        const auto it = runs_by_cars.find(n);
        md << " " << (it == runs_by_cars.end() ? std::string("-") : cell(*it->second)) << " |";
      }
      md << "\n";
    }
  };
  std::ofstream md(out_dir + "/tables.md");
  mode_by_cars(md, "AP@0.5 / AP@0.7 (vehicles) per number of cars (cf. the paper's Table 2)", [](const nlohmann::json& r) {
    return format("%.3f", r["ap50"].get<double>()) + " / " + format("%.3f", r["ap70"].get<double>());
  });
  md << "\n## Query-camera pairs per frame (cf. the paper's Table 5)\n\n| N_car | N_ori | N_act | P = N_act / N_ori |\n|---|---|---|---|\n";
  if (const auto active = by_mode.find(config::name_of(config::MODE_ACTIVE)); active != by_mode.end()) {
    for (const auto& [n, r] : active->second) {
      const double ori = (*r)["n_ori_per_frame"], act = (*r)["n_act_per_frame"];
      md << "| " << n << " | " << format("%.0f", ori) << " | " << format("%.0f", act) << " | "
         << format("%.1f%%", 100 * act / std::max(ori, 1.0)) << " |\n";
    }
  }
  md << "\n";
  mode_by_cars(md, "Bytes per frame (pose + request + response, payload and RTPS overhead)",
               [](const nlohmann::json& r) { return human_bytes(r["bytes_per_frame"]["total"]); });
}

void write_eps_sweep(const std::string& out_dir, const std::vector<nlohmann::json>& runs) {
  std::ofstream csv(out_dir + "/eps_sweep.csv");
  csv << "eps,n_cars,ap50,ap70,n_ori,n_act,bytes_total\n";
  for (const nlohmann::json& r : runs) {
    csv << r["eps"] << ',' << r["n_cars"] << ',' << r["ap50"] << ',' << r["ap70"] << ',' << r["n_ori_per_frame"] << ','
        << r["n_act_per_frame"] << ',' << r["bytes_per_frame"]["total"] << '\n';
  }
}

}  // namespace actformer::launcher
