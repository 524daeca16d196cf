#include "sim_harness/launcher/fault_report.h"

#include <algorithm>
#include <map>

#include <cmath>

#include "common/config/vocabulary.h"

namespace actformer::launcher {
namespace {

bool contributed(const config::FrameRecord& record, uint32_t agent_id) {
  for (const config::PartnerOutcome& p : record.partners()) {
    if (p.agent_id() == agent_id) return config::outcome_kind(p) == config::OUTCOME_OK;
  }
  return false;
}

bool target_contributed(const config::FrameRecord& record, const std::string& target) {
  if (target.rfind("agent_", 0) == 0) return contributed(record, static_cast<uint32_t>(std::stoul(target.substr(6))));
  return frame_complete(record) && record.partners_size() > 0;
}

// Equal up to float rounding: fusion adds partner evidence in arrival order.
bool same_box(const config::Box& a, const config::Box& b) {
  const float kTolerance = 1e-3f;
  return a.object_class() == b.object_class() && std::abs(a.x() - b.x()) < kTolerance && std::abs(a.y() - b.y()) < kTolerance &&
         std::abs(a.z() - b.z()) < kTolerance && std::abs(a.length() - b.length()) < kTolerance &&
         std::abs(a.width() - b.width()) < kTolerance && std::abs(a.yaw() - b.yaw()) < kTolerance &&
         std::abs(a.score() - b.score()) < kTolerance;
}

}  // namespace

bool frame_complete(const config::FrameRecord& record) {
  return std::all_of(record.partners().begin(), record.partners().end(), [](const config::PartnerOutcome& p) {
    const config::OutcomeKind kind = config::outcome_kind(p);
    return kind == config::OUTCOME_OK || kind == config::OUTCOME_NOT_ASKED;
  });
}

std::vector<Recovery> recoveries(const nlohmann::json& fault_events, const std::vector<config::FrameRecord>& records) {
  std::vector<Recovery> out;
  if (!fault_events.is_array()) return out;
  for (const nlohmann::json& event : fault_events) {
    const std::string action = event.value("action", "");
    if (action != "restart" && action != "cont" && action != "heal") continue;
    Recovery r{action, event.value("target", "")};
    const int64_t at = event.value("wall_time_ns", int64_t{0});
    for (const config::FrameRecord& record : records) {
      if (record.wall_time_ns() > at && target_contributed(record, r.target)) {
        r.seconds = static_cast<double>(record.wall_time_ns() - at) * 1e-9;
        break;
      }
    }
    out.push_back(r);
  }
  return out;
}

double longest_outage_s(const std::vector<config::FrameRecord>& records, uint32_t agent_id) {
  double longest = 0;
  int64_t outage_start = -1;
  for (const config::FrameRecord& record : records) {
    const bool ok = contributed(record, agent_id);
    if (!ok && outage_start < 0) outage_start = record.wall_time_ns();
    if (ok && outage_start >= 0) {
      longest = std::max(longest, static_cast<double>(record.wall_time_ns() - outage_start) * 1e-9);
      outage_start = -1;
    }
  }
  if (outage_start >= 0 && !records.empty()) {  // never came back: the outage lasts to the end
    longest = std::max(longest, static_cast<double>(records.back().wall_time_ns() - outage_start) * 1e-9);
  }
  return longest;
}

DetectionAgreement compare_detections(const std::vector<config::FrameRecord>& run,
                                      const std::vector<config::FrameRecord>& fault_free) {
  std::map<uint64_t, const config::FrameRecord*> reference;
  for (const config::FrameRecord& r : fault_free) {
    if (frame_complete(r)) reference.emplace(r.frame_id(), &r);
  }
  DetectionAgreement agreement;
  for (const config::FrameRecord& r : run) {
    const auto it = reference.find(r.frame_id());
    if (!frame_complete(r) || it == reference.end()) continue;
    ++agreement.compared;
    const auto& a = r.detections();
    const auto& b = it->second->detections();
    bool same = a.size() == b.size();
    for (int i = 0; same && i < a.size(); ++i) same = same_box(a[i], b[i]);
    agreement.identical += same;
  }
  return agreement;
}

}  // namespace actformer::launcher
