#pragma once
// What a run under faults did, from its records (each stamped with the
// wall time the ego finished it) and the launcher's fault events:
//   - recovery: seconds from a restart, cont or heal event until the target
//     contributed again (an agent: its outcome ok; the world or the ego:
//     every partner ok), or -1 if it never did;
//   - outage: the longest stretch during which a partner did not contribute,
//     in seconds from its first missing frame to its next ok one;
//   - same detections: how many frames, of those complete in both runs,
//     carry the detections of a fault-free run, equal up to float rounding
//     (1e-3; fusion adds partner evidence in arrival order). Corruption
//     must never reach fusion.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "actformer/config/record.pb.h"

namespace actformer::launcher {

struct Recovery {
  std::string action, target;
  double seconds = -1;  // -1: never recovered
};

std::vector<Recovery> recoveries(const nlohmann::json& fault_events, const std::vector<config::FrameRecord>& records);

// The longest outage of agent `agent_id`, in seconds (0 if it never missed a
// frame; one that never ends lasts until the last record).
double longest_outage_s(const std::vector<config::FrameRecord>& records, uint32_t agent_id);

struct DetectionAgreement {
  int compared = 0;  // frames complete in both runs
  int identical = 0;
};
DetectionAgreement compare_detections(const std::vector<config::FrameRecord>& run,
                                      const std::vector<config::FrameRecord>& fault_free);

// True when every partner of the frame answered (or was not asked).
bool frame_complete(const config::FrameRecord& record);

}  // namespace actformer::launcher
