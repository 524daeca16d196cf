#pragma once
// The age gate (docs/WIRE.md, "Clocks"): whether a partner's pose is fresh
// enough to ask it about the ego's frame. The pose's capture stamp (the
// partner's clock) is converted into ego time with the partner's clock
// estimate, then its age against the ego's own frame must be within
// max_partner_age_ms plus the estimate's uncertainty (half the delay of the
// exchange it rests on: a response that queued behind megabytes measures
// an offset as wrong as half its delay, and the partner is not refused for
// it); older is "stale_pose", newer "future_pose". Without
// an estimate (a partner never answered yet) the raw stamps are compared
// and the bound widened by max_clock_offset_ms, so the first exchange can
// happen and measure the clock. An estimate under which the gate refused a
// partner kForgetAfterRefused frames in a row is dropped from the clocks
// (its clock may have stepped while nothing was exchanged), so the next
// frame measures it again.
//
// Not thread-safe: the ego node calls it from its one thread. Holds one
// counter per partner the clocks hold (bounded as they are).

#include <cstdint>
#include <map>
#include <optional>

#include "actformer/config/record.pb.h"
#include "ego/clock_estimator.h"

namespace actformer::ego {

class AgeGate {
 public:
  static constexpr int kForgetAfterRefused = 8;
  AgeGate(double max_partner_age_ms, double max_clock_offset_ms)
      : max_partner_age_ms_(max_partner_age_ms), max_clock_offset_ms_(max_clock_offset_ms) {}

  // The outcome that keeps `agent` out of the ego's frame stamped
  // `ego_stamp_ns`, if any; may make `clocks` forget the agent's estimate.
  std::optional<config::OutcomeKind> check(uint32_t agent, uint64_t ego_stamp_ns, uint64_t capture_stamp_ns, PartnerClocks& clocks);

 private:
  double max_partner_age_ms_, max_clock_offset_ms_;
  std::map<uint32_t, int> refused_under_estimate_;  // per partner, consecutive frames
};

}  // namespace actformer::ego
