#include "ego/age_gate.h"

#include <spdlog/spdlog.h>

#include <cmath>

namespace actformer::ego {

std::optional<config::OutcomeKind> AgeGate::check(uint32_t agent, uint64_t ego_stamp_ns, uint64_t capture_stamp_ns, PartnerClocks& clocks) {
  const std::optional<ClockEstimate> clock = clocks.estimate(agent);
  // The capture in ego time: the partner's stamp minus its clock's offset.
  const double capture_ms = static_cast<double>(capture_stamp_ns) * 1e-6 - (clock ? clock->offset_ms : 0.0);
  const double age_ms = static_cast<double>(ego_stamp_ns) * 1e-6 - capture_ms;
  // The true offset lies within the estimate +- its uncertainty: refuse only
  // a capture that no offset in that interval makes fresh.
  const double bound_ms = max_partner_age_ms_ + (clock ? clock->uncertainty_ms : max_clock_offset_ms_);
  if (std::abs(age_ms) <= bound_ms) {
    refused_under_estimate_.erase(agent);
    return std::nullopt;
  }
  if (clock && ++refused_under_estimate_[agent] >= kForgetAfterRefused) {
    spdlog::warn("ego: agent {} refused by the age gate {} frames in a row under a clock offset of {:.1f} ms; measuring its clock again",
                 agent, kForgetAfterRefused, clock->offset_ms);
    clocks.forget(agent);
    refused_under_estimate_.erase(agent);
  }
  return age_ms > 0 ? config::OUTCOME_STALE_POSE : config::OUTCOME_FUTURE_POSE;
}

}  // namespace actformer::ego
