#include "ego/clock_estimator.h"

#include <algorithm>
#include <cmath>

namespace actformer::ego {

namespace {

constexpr int64_t kMaxStampNs = int64_t{1} << 62;

bool in_range(int64_t t) { return t > 0 && t < kMaxStampNs; }

// Slack for drift and stamping jitter when two exchanges are compared.
constexpr double kAgreeSlackMs = 1.0;

// The intervals offset +- delay / 2 of two exchanges overlap (both can hold
// the true offset), up to kAgreeSlackMs.
bool agree(double offset_a, double delay_a, double offset_b, double delay_b) {
  return std::abs(offset_a - offset_b) <= (delay_a + delay_b) / 2 + kAgreeSlackMs;
}

}  // namespace

ExchangeVerdict ClockEstimator::add(const ClockExchange& e) {
  if (e.t0 == 0 || e.t1 == 0 || e.t2 == 0 || e.t3 == 0) return ExchangeVerdict::kUnstamped;
  if (!in_range(e.t0) || !in_range(e.t1) || !in_range(e.t2) || !in_range(e.t3)) return ExchangeVerdict::kOutOfRange;
  // In range, every difference fits in an int64 and, in ms, in a double.
  const double round_trip_ms = static_cast<double>(e.t3 - e.t0) * 1e-6;
  const double held_ms = static_cast<double>(e.t2 - e.t1) * 1e-6;
  const double delay_ms = round_trip_ms - held_ms;
  if (round_trip_ms < 0 || held_ms < 0 || delay_ms < 0 || delay_ms > kMaxDelayMs) return ExchangeVerdict::kNotCausal;
  const double offset_ms = (static_cast<double>(e.t1 - e.t0) + static_cast<double>(e.t2 - e.t3)) * 0.5e-6;
  if (!std::isfinite(offset_ms)) return ExchangeVerdict::kOutOfRange;

  const auto current = estimate();
  if (current && !agree(current->offset_ms, current->delay_ms, offset_ms, delay_ms)) {
    disagreeing_.push_back({offset_ms, delay_ms});
    if (disagreeing_.size() >= kStepAfter) {  // the clock stepped: only these describe it now
      window_ = std::move(disagreeing_);
      disagreeing_.clear();
    }
    return ExchangeVerdict::kUsed;
  }
  disagreeing_.clear();
  window_.push_back({offset_ms, delay_ms});
  while (window_.size() > kWindow) window_.pop_front();
  return ExchangeVerdict::kUsed;
}

std::optional<ClockEstimate> ClockEstimator::estimate() const {
  if (window_.empty()) return std::nullopt;
  // The least delay; among equals the newest (it carries the least drift).
  auto best = window_.begin();
  for (auto it = window_.begin(); it != window_.end(); ++it) {
    if (it->delay_ms <= best->delay_ms) best = it;
  }
  return ClockEstimate{best->offset_ms, best->delay_ms / 2, best->delay_ms, window_.size()};
}

PartnerClocks::Partner* PartnerClocks::partner(uint32_t agent) {
  auto it = partners_.find(agent);
  if (it != partners_.end()) return &it->second;
  if (partners_.size() >= max_agents_) {
    ++counters_.too_many_agents;
    return nullptr;
  }
  return &partners_[agent];
}

void PartnerClocks::sent(uint32_t agent, uint64_t request_id, int64_t t0) {
  Partner* p = partner(agent);
  if (p == nullptr) return;
  p->requests.push_back({request_id, t0, false});
  while (p->requests.size() > kRemembered) p->requests.pop_front();
}

void PartnerClocks::answered(uint32_t agent, uint64_t request_id, int64_t echoed_t0, int64_t t1, int64_t t2, int64_t t3) {
  const auto it = partners_.find(agent);
  if (it == partners_.end()) {
    ++counters_.unknown_request;
    return;
  }
  Partner& p = it->second;
  const auto request = std::find_if(p.requests.begin(), p.requests.end(), [&](const Request& r) { return r.id == request_id; });
  if (request == p.requests.end() || (echoed_t0 != 0 && echoed_t0 != request->t0)) {
    ++counters_.unknown_request;
    return;
  }
  if (request->answered) return;  // a further part of the answer, or a duplicate: no second exchange
  request->answered = true;
  switch (p.clock.add({request->t0, t1, t2, t3})) {
    case ExchangeVerdict::kUsed: ++counters_.used; break;
    case ExchangeVerdict::kUnstamped: ++counters_.unstamped; break;
    case ExchangeVerdict::kOutOfRange: ++counters_.out_of_range; break;
    case ExchangeVerdict::kNotCausal: ++counters_.not_causal; break;
  }
}

void PartnerClocks::forget(uint32_t agent) {
  if (const auto it = partners_.find(agent); it != partners_.end()) it->second.clock = ClockEstimator{};
}

std::optional<ClockEstimate> PartnerClocks::estimate(uint32_t agent) const {
  const auto it = partners_.find(agent);
  return it == partners_.end() ? std::nullopt : it->second.clock.estimate();
}

std::map<uint32_t, ClockEstimate> PartnerClocks::estimates() const {
  std::map<uint32_t, ClockEstimate> out;
  for (const auto& [agent, p] : partners_) {
    if (auto e = p.clock.estimate()) out.emplace(agent, *e);
  }
  return out;
}

}  // namespace actformer::ego
