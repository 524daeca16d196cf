#include "ego/partner_answer.h"

#include <algorithm>

namespace actformer::ego {

Ask* PartnerAnswer::ask_of(uint64_t request_id) {
  const auto it = std::find_if(asks.begin(), asks.end(), [&](const Ask& a) { return a.request_id == request_id; });
  return it == asks.end() ? nullptr : &*it;
}

std::vector<uint32_t> PartnerAnswer::missing() const {
  std::vector<uint32_t> out;
  for (uint32_t camera : wanted) {
    if (!held.count(camera)) out.push_back(camera);
  }
  return out;
}

bool PartnerAnswer::lost_now() const { return !asks.empty() && asks.back().last_part_seen && !complete(); }

void PartnerAnswer::saw_part(Ask& ask, uint32_t part, uint32_t parts) {
  if (part + 1 == parts) ask.last_part_seen = true;  // ordered stream: whatever of it is still missing is lost
}

bool PartnerAnswer::duplicate(uint32_t camera) {
  if (!held.count(camera)) return false;
  ++duplicates;
  return true;
}

void PartnerAnswer::take(const Ask& ask, uint32_t camera, CameraSamples samples, std::size_t feature_bytes, int64_t arrived_ns) {
  held.emplace(camera, std::move(samples));
  held_feature_bytes += feature_bytes;
  last_part_ns = arrived_ns;
  recovered += ask.attempt > 0 ? 1 : 0;
}

}  // namespace actformer::ego
