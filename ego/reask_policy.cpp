#include "ego/reask_policy.h"

#include <algorithm>
#include <cmath>

namespace actformer::ego {

ReaskPolicy::Verdict ReaskPolicy::decide(uint32_t agent, bool lost, double waited_ms, double remaining_ms, uint32_t reasks) const {
  const bool due = lost || waited_ms >= wait_ms(agent);
  if (!due) return Verdict::kNotDue;
  if (reasks >= static_cast<uint32_t>(std::max(0, options_.max_reasks))) return Verdict::kExhausted;
  if (remaining_ms < std::max(answer_ms(agent), options_.min_wait_ms)) return Verdict::kTooLate;
  return Verdict::kReask;
}

void ReaskPolicy::answered(uint32_t agent, double ms) {
  if (!std::isfinite(ms) || ms < 0) return;
  const auto it = answer_ms_.find(agent);
  if (it == answer_ms_.end()) {
    if (answer_ms_.size() < options_.max_partners) answer_ms_.emplace(agent, AnswerTime{ms, ms / 2});
    return;
  }
  AnswerTime& t = it->second;  // RFC 6298, 2.3: the deviation first, from the old mean
  t.deviation_ms = 0.75 * t.deviation_ms + 0.25 * std::abs(t.mean_ms - ms);
  t.mean_ms = 0.875 * t.mean_ms + 0.125 * ms;
}

std::optional<double> ReaskPolicy::measured_ms(uint32_t agent) const {
  const auto it = answer_ms_.find(agent);
  if (it == answer_ms_.end()) return std::nullopt;
  return it->second.mean_ms;
}

double ReaskPolicy::answer_ms(uint32_t agent) const {
  return measured_ms(agent).value_or(options_.unmeasured_fraction * frame_deadline_ms_);
}

double ReaskPolicy::wait_ms(uint32_t agent) const {
  const auto it = answer_ms_.find(agent);
  const double mean = answer_ms(agent);
  const double deviation = it == answer_ms_.end() ? 0.0 : it->second.deviation_ms;
  return std::max({options_.min_wait_ms, options_.wait_factor * mean, mean + 4 * deviation});
}

}  // namespace actformer::ego
