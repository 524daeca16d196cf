#pragma once
// NTP-style estimates of the partners' clocks (docs/WIRE.md, "Clocks").
// One exchange gives four stamps: t0 the ego wrote a QueryRequest (ego
// clock), t1 the agent received it and t2 it wrote the FeatureResponse
// (agent clock), t3 the response arrived (ego clock). Its
//   offset = ((t1 - t0) + (t2 - t3)) / 2   (partner clock minus ego clock)
//   delay  = (t3 - t0) - (t2 - t1)         (the round trip on the wire)
// bound the true offset to offset +- delay / 2 whatever the asymmetry of
// the two directions.
//
// ClockEstimator keeps the last kWindow usable exchanges of one partner and
// estimates from the one of least delay (NTP's clock filter): estimate =
// that exchange's offset, uncertainty = its delay / 2. Under drift an
// exchange i frames old is off by drift x its age, which the window bounds
// (8 exchanges of 100 ms at 100 ppm: 0.08 ms). When the partner's clock
// steps (a restarted vehicle), kStepAfter exchanges in a row that disagree
// with the estimate (their interval offset +- delay / 2 and the estimate's
// do not overlap, with 1 ms of slack) replace the window; fewer are held
// aside, so a lone outlier never moves the estimate.
//
// An exchange is ignored, and counted by why, when a stamp is 0 (not
// stamped: a peer that does not take part) or out of (0, 2^62) ns, or
// when it is not causal: t3 < t0, t2 < t1, or a delay below 0 or over
// kMaxDelayMs (a response to a request of long ago).
//
// PartnerClocks holds one estimator per agent, at most max_agents of them
// (further agents are refused, counted). It takes t0 from its own note of
// the request (sent()), the last kRemembered per agent: a response to a
// request it does not remember (of an earlier run of the ego, replayed from
// a transient-local history), or whose echoed t0 is neither 0 nor the one
// noted, is ignored and counted. An answer comes in parts (one per camera):
// the first to arrive is the exchange, the others (and duplicates) are
// ignored uncounted. Memory is bounded: kWindow exchanges and
// kRemembered requests per agent. Not thread-safe: the ego node calls it
// from its one thread.

#include <cstdint>
#include <deque>
#include <map>
#include <optional>

namespace actformer::ego {

struct ClockExchange {
  int64_t t0 = 0, t1 = 0, t2 = 0, t3 = 0;  // ns; 0: not stamped
};

struct ClockEstimate {
  double offset_ms = 0;       // partner clock minus ego clock
  double uncertainty_ms = 0;  // half the delay of the exchange it rests on
  double delay_ms = 0;
  std::size_t exchanges = 0;  // in the window
};

enum class ExchangeVerdict { kUsed, kUnstamped, kOutOfRange, kNotCausal };

class ClockEstimator {
 public:
  static constexpr std::size_t kWindow = 8;
  static constexpr std::size_t kStepAfter = 3;
  static constexpr double kMaxDelayMs = 10'000;

  ExchangeVerdict add(const ClockExchange& exchange);
  std::optional<ClockEstimate> estimate() const;

 private:
  struct Sample {
    double offset_ms, delay_ms;
  };
  std::deque<Sample> window_;       // oldest first, at most kWindow
  std::deque<Sample> disagreeing_;  // the consecutive exchanges since the last that agreed with the estimate, fewer than kStepAfter
};

// Exchanges used, and ignored by why, over all partners.
struct ClockCounters {
  uint64_t used = 0, unstamped = 0, out_of_range = 0, not_causal = 0, unknown_request = 0, too_many_agents = 0;
};

class PartnerClocks {
 public:
  static constexpr std::size_t kRemembered = 16;
  explicit PartnerClocks(std::size_t max_agents = 256) : max_agents_(max_agents) {}

  // The ego wrote request `request_id` to `agent` at t0 (its clock).
  void sent(uint32_t agent, uint64_t request_id, int64_t t0);
  // Its response arrived at t3 (ego clock) with the echoed t0 and the agent's t1, t2.
  void answered(uint32_t agent, uint64_t request_id, int64_t echoed_t0, int64_t t1, int64_t t2, int64_t t3);
  // Drops the agent's estimate (its clock may have stepped); remembered requests stay.
  void forget(uint32_t agent);
  std::optional<ClockEstimate> estimate(uint32_t agent) const;
  // Every partner with an estimate.
  std::map<uint32_t, ClockEstimate> estimates() const;
  const ClockCounters& counters() const { return counters_; }

 private:
  struct Request {
    uint64_t id;
    int64_t t0;
    bool answered;  // its first part arrived: the exchange was taken
  };
  struct Partner {
    ClockEstimator clock;
    std::deque<Request> requests;  // oldest first
  };
  Partner* partner(uint32_t agent);  // null past max_agents (counted)
  std::size_t max_agents_;
  std::map<uint32_t, Partner> partners_;
  ClockCounters counters_;
};

}  // namespace actformer::ego
