// The age gate alone: ages measured in ego time through the partner's clock
// estimate, the widened bound before one exists, and an estimate dropped
// after kForgetAfterRefused refusals in a row.

#include <gtest/gtest.h>

#include "ego/age_gate.h"

namespace actformer::ego {
namespace {

constexpr int64_t kMs = 1'000'000;
constexpr uint64_t kEgoStamp = 10'000 * kMs;

// An exchange with no delay that measures `offset_ms` for `agent`.
void measure(PartnerClocks& clocks, uint32_t agent, uint64_t request_id, int64_t offset_ms) {
  const int64_t t0 = 1'700'000'000'000 * kMs;
  clocks.sent(agent, request_id, t0);
  clocks.answered(agent, request_id, t0, t0 + offset_ms * kMs, t0 + offset_ms * kMs + 5 * kMs, t0 + 5 * kMs);
}

TEST(AgeGate, MeasuresAgesInEgoTimeThroughTheEstimate) {
  PartnerClocks clocks;
  AgeGate gate(250, 5000);
  const uint64_t two_s_ahead = kEgoStamp + 2000 * kMs;
  EXPECT_FALSE(gate.check(2, kEgoStamp, two_s_ahead, clocks)) << "no estimate: the widened bound";
  EXPECT_EQ(gate.check(2, kEgoStamp, kEgoStamp + 5300 * kMs, clocks), config::OUTCOME_FUTURE_POSE);
  measure(clocks, 2, 1, 2000);
  EXPECT_FALSE(gate.check(2, kEgoStamp, two_s_ahead, clocks));
  EXPECT_FALSE(gate.check(2, kEgoStamp, two_s_ahead - 240 * kMs, clocks));
  EXPECT_EQ(gate.check(2, kEgoStamp, two_s_ahead - 400 * kMs, clocks), config::OUTCOME_STALE_POSE) << "400 ms old in ego time";
  EXPECT_EQ(gate.check(2, kEgoStamp, two_s_ahead + 400 * kMs, clocks), config::OUTCOME_FUTURE_POSE);
}

TEST(AgeGate, AnEstimateCountsWithItsUncertainty) {
  PartnerClocks clocks;
  AgeGate gate(250, 5000);
  // The request arrived at once, the response 3 s after it was sent (it
  // queued behind other answers): the exchange measures -1.5 s +- 1.5 s for
  // a clock that is in fact the ego's.
  const int64_t t0 = 1'700'000'000'000 * kMs;
  clocks.sent(4, 1, t0);
  clocks.answered(4, 1, t0, t0, t0 + 5 * kMs, t0 + 3005 * kMs);
  ASSERT_TRUE(clocks.estimate(4));
  ASSERT_NEAR(clocks.estimate(4)->offset_ms, -1500, 1e-6);
  ASSERT_NEAR(clocks.estimate(4)->uncertainty_ms, 1500, 1e-6);
  EXPECT_FALSE(gate.check(4, kEgoStamp, kEgoStamp, clocks)) << "a capture of the ego's own instant is fresh for an offset of 0, which the exchange allows";
  EXPECT_FALSE(gate.check(4, kEgoStamp, kEgoStamp - 1700 * kMs, clocks)) << "fresh for an offset of -1.5 s";
  EXPECT_EQ(gate.check(4, kEgoStamp, kEgoStamp + 2000 * kMs, clocks), config::OUTCOME_FUTURE_POSE) << "2 s ahead: beyond 250 ms for every offset in [-3 s, 0]";
  EXPECT_EQ(gate.check(4, kEgoStamp, kEgoStamp - 3500 * kMs, clocks), config::OUTCOME_STALE_POSE);
}

TEST(AgeGate, WithoutTheWideningTheRawStampsAreGated) {
  PartnerClocks clocks;
  AgeGate gate(250, 0);
  EXPECT_EQ(gate.check(1, kEgoStamp, kEgoStamp + 500 * kMs, clocks), config::OUTCOME_FUTURE_POSE);
  EXPECT_EQ(gate.check(1, kEgoStamp, kEgoStamp - 500 * kMs, clocks), config::OUTCOME_STALE_POSE);
  EXPECT_FALSE(gate.check(1, kEgoStamp, kEgoStamp - 100 * kMs, clocks));
}

TEST(AgeGate, AnEstimateRefusedTooOftenIsForgotten) {
  PartnerClocks clocks;
  AgeGate gate(250, 5000);
  measure(clocks, 3, 1, 0);
  const uint64_t stepped = kEgoStamp + 900 * kMs;  // its clock stepped 900 ms ahead
  for (int i = 1; i < AgeGate::kForgetAfterRefused; ++i) EXPECT_EQ(gate.check(3, kEgoStamp, stepped, clocks), config::OUTCOME_FUTURE_POSE);
  EXPECT_TRUE(clocks.estimate(3));
  EXPECT_FALSE(gate.check(3, kEgoStamp, kEgoStamp, clocks)) << "a fresh pose resets the count";
  for (int i = 1; i <= AgeGate::kForgetAfterRefused; ++i) EXPECT_EQ(gate.check(3, kEgoStamp, stepped, clocks), config::OUTCOME_FUTURE_POSE);
  EXPECT_FALSE(clocks.estimate(3));
  EXPECT_FALSE(gate.check(3, kEgoStamp, stepped, clocks)) << "no estimate again: the widened bound";
}

}  // namespace
}  // namespace actformer::ego
