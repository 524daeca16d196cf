// The clock estimator against a simulated partner clock of known skew and
// drift, exchanged with over jittered, asymmetric links (the response far
// slower than the request, as a multi-MB answer is): within 5 ms after 10
// exchanges and inside its own uncertainty; bounded in memory; unstamped,
// out-of-range and acausal exchanges ignored and counted; a stepped clock
// followed; replays and duplicates refused.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "ego/clock_estimator.h"

namespace actformer::ego {
namespace {

// A partner whose clock reads true time + skew + drift x (t - start).
struct SimulatedLink {
  double skew_ms = 0, drift_ppm = 0;
  int64_t start_ns = 1'700'000'000'000'000'000;  // ego clock, ns since the epoch
  int64_t now_ns = start_ns;                      // the ego's (true) time
  std::mt19937_64 random{7};

  double offset_ms_at(int64_t t) const { return skew_ms + drift_ppm * 1e-6 * static_cast<double>(t - start_ns) * 1e-6; }
  int64_t partner_clock(int64_t t) const { return t + static_cast<int64_t>(std::llround(offset_ms_at(t) * 1e6)); }
  int64_t ms(double lo, double hi) { return static_cast<int64_t>(std::uniform_real_distribution<double>(lo, hi)(random) * 1e6); }

  // One exchange, then 100 ms until the next frame.
  ClockExchange exchange() {
    ClockExchange e;
    e.t0 = now_ns;
    const int64_t arrive = e.t0 + ms(0.2, 2.0);     // a small request
    const int64_t leave = arrive + ms(5.0, 40.0);    // the agent queues and serves it
    const int64_t back = leave + ms(1.0, 10.0);      // a large response, up to 5x slower
    e.t1 = partner_clock(arrive);
    e.t2 = partner_clock(leave);
    e.t3 = back;
    now_ns = back + 100'000'000;
    return e;
  }
};

void expect_tracks(double skew_ms, double drift_ppm, uint64_t seed) {
  SimulatedLink link;
  link.random.seed(seed);
  link.skew_ms = skew_ms;
  link.drift_ppm = drift_ppm;
  ClockEstimator clock;
  EXPECT_FALSE(clock.estimate());
  for (int i = 0; i < 10; ++i) ASSERT_EQ(clock.add(link.exchange()), ExchangeVerdict::kUsed);
  const auto e = clock.estimate();
  ASSERT_TRUE(e);
  const double truth = link.offset_ms_at(link.now_ns);
  EXPECT_NEAR(e->offset_ms, truth, 5.0) << "skew " << skew_ms << " ms, drift " << drift_ppm << " ppm";
  // NTP's bound: the truth lies within offset +- delay / 2 (plus the drift since that exchange).
  EXPECT_LE(std::abs(e->offset_ms - truth), e->uncertainty_ms + std::abs(drift_ppm) * 1e-6 * 1500.0);
  EXPECT_GT(e->uncertainty_ms, 0.0);
  EXPECT_EQ(e->exchanges, ClockEstimator::kWindow);
}

TEST(ClockEstimator, KnownSkewAndDriftWithinFiveMsAfterTenExchanges) {
  uint64_t seed = 1;
  for (double skew : {0.0, 100.0, 500.0, 2000.0, -750.0}) {
    for (double drift : {0.0, 50.0, -200.0}) expect_tracks(skew, drift, seed++);
  }
}

TEST(ClockEstimator, MemoryIsBoundedByTheWindow) {
  SimulatedLink link;
  link.skew_ms = 500;
  link.drift_ppm = 30;
  ClockEstimator clock;
  for (int i = 0; i < 2000; ++i) clock.add(link.exchange());
  EXPECT_EQ(clock.estimate()->exchanges, ClockEstimator::kWindow);
  EXPECT_NEAR(clock.estimate()->offset_ms, link.offset_ms_at(link.now_ns), 5.0) << "drift over 200 s of exchanges";
}

TEST(ClockEstimator, UnstampedOutOfRangeAndAcausalExchangesAreIgnored) {
  SimulatedLink link;
  link.skew_ms = 2000;
  ClockEstimator clock;
  const ClockExchange good = link.exchange();
  ASSERT_EQ(clock.add(good), ExchangeVerdict::kUsed);
  const ClockEstimate before = *clock.estimate();

  ClockExchange e = good;
  e.t1 = 0;  // a peer that does not stamp
  EXPECT_EQ(clock.add(e), ExchangeVerdict::kUnstamped);
  e = good;
  e.t3 = 0;
  EXPECT_EQ(clock.add(e), ExchangeVerdict::kUnstamped);
  e = good;
  e.t2 = std::numeric_limits<int64_t>::max();  // would overflow the differences
  EXPECT_EQ(clock.add(e), ExchangeVerdict::kOutOfRange);
  e = good;
  e.t0 = -5;
  EXPECT_EQ(clock.add(e), ExchangeVerdict::kOutOfRange);
  e = good;
  e.t3 = e.t0 - 1;  // arrived before it was asked
  EXPECT_EQ(clock.add(e), ExchangeVerdict::kNotCausal);
  e = good;
  std::swap(e.t1, e.t2);  // sent before received
  EXPECT_EQ(clock.add(e), ExchangeVerdict::kNotCausal);
  e = good;
  e.t2 = e.t1 + (e.t3 - e.t0) + 1'000'000;  // held longer than the round trip: negative delay
  EXPECT_EQ(clock.add(e), ExchangeVerdict::kNotCausal);
  e = good;
  e.t3 = e.t0 + static_cast<int64_t>((ClockEstimator::kMaxDelayMs + 1000) * 1e6);  // an answer of long ago
  EXPECT_EQ(clock.add(e), ExchangeVerdict::kNotCausal);

  const ClockEstimate after = *clock.estimate();
  EXPECT_EQ(after.offset_ms, before.offset_ms);
  EXPECT_EQ(after.exchanges, 1u);
}

TEST(ClockEstimator, FollowsAClockThatStepped) {
  SimulatedLink link;
  link.skew_ms = 500;
  ClockEstimator clock;
  for (int i = 0; i < 10; ++i) clock.add(link.exchange());
  link.skew_ms = 1300;  // the partner restarted with another clock
  for (std::size_t i = 0; i < ClockEstimator::kStepAfter; ++i) clock.add(link.exchange());
  EXPECT_NEAR(clock.estimate()->offset_ms, 1300, 5.0);
  EXPECT_EQ(clock.estimate()->exchanges, ClockEstimator::kStepAfter);
}

TEST(PartnerClocks, TakesT0FromItsOwnNoteAndRefusesReplaysAndDuplicates) {
  SimulatedLink link;
  link.skew_ms = 2000;
  PartnerClocks clocks(2);
  ClockExchange e = link.exchange();
  clocks.sent(1, 7, e.t0);
  clocks.answered(1, 8, e.t0, e.t1, e.t2, e.t3);  // a request id it never sent (an earlier run's)
  clocks.answered(1, 7, e.t0 + 1, e.t1, e.t2, e.t3);  // an echo that is not what it sent
  EXPECT_EQ(clocks.counters().unknown_request, 2u);
  EXPECT_FALSE(clocks.estimate(1));
  clocks.answered(1, 7, 0, e.t1, e.t2, e.t3);  // no echo: its own note of t0 serves
  ASSERT_TRUE(clocks.estimate(1));
  EXPECT_NEAR(clocks.estimate(1)->offset_ms, 2000, 25.0);
  clocks.answered(1, 7, e.t0, e.t1, e.t2 + 1'000'000, e.t3 + 2'000'000);  // a further part of the answer, or the same again
  EXPECT_EQ(clocks.counters().unknown_request, 2u) << "a further part of a known request is no unknown request";
  EXPECT_EQ(clocks.counters().used, 1u) << "one request, one exchange";

  clocks.sent(2, 1, e.t0);
  clocks.sent(3, 1, e.t0);  // past max_agents
  EXPECT_EQ(clocks.counters().too_many_agents, 1u);
  EXPECT_EQ(clocks.estimates().size(), 1u);
  clocks.forget(1);
  EXPECT_FALSE(clocks.estimate(1));
}

TEST(PartnerClocks, RemembersABoundedNumberOfRequests) {
  SimulatedLink link;
  PartnerClocks clocks;
  const ClockExchange e = link.exchange();
  for (uint64_t id = 1; id <= 100; ++id) clocks.sent(1, id, e.t0);
  clocks.answered(1, 1, e.t0, e.t1, e.t2, e.t3);  // long forgotten
  EXPECT_EQ(clocks.counters().unknown_request, 1u);
  clocks.answered(1, 100 - PartnerClocks::kRemembered + 1, e.t0, e.t1, e.t2, e.t3);  // the oldest still held
  EXPECT_EQ(clocks.counters().used, 1u);
}

}  // namespace
}  // namespace actformer::ego
