// The wire model's hand-computed overheads and the meter's bookkeeping.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "common/accounting/bandwidth_meter.h"

namespace actformer::accounting {
namespace {

TEST(WireModel, SmallSampleIsOneDataMessage) {
  const WireModel udp = WireModel::udp();
  EXPECT_EQ(udp.messages_for(1000), 1u);
  EXPECT_EQ(udp.overhead_for(1000), 28u + 20 + 12 + 24);
}

TEST(WireModel, LargeSampleIsFragmented) {
  const WireModel udp = WireModel::udp();  // 65500 - 68 = 65432 payload bytes per fragment
  EXPECT_EQ(udp.messages_for(65432 * 3), 3u);
  EXPECT_EQ(udp.messages_for(65432 * 3 + 1), 4u);
  EXPECT_EQ(udp.overhead_for(65432 * 3), 3u * (28 + 20 + 12 + 36));
  const WireModel shm = WireModel::shared_memory(16u << 20);
  EXPECT_EQ(shm.messages_for(4u << 20), 1u);
  EXPECT_EQ(shm.overhead_for(4u << 20), 20u + 12 + 24);
}

TEST(BandwidthMeter, CountsPerTopicPeerAndFrame) {
  BandwidthMeter meter(WireModel::udp(), 2);
  meter.record(Direction::kSent, "QueryRequest", "agent_1", 5, 100);
  meter.record(Direction::kSent, "QueryRequest", "agent_2", 5, 50);
  meter.record(Direction::kReceived, "FeatureResponse", "agent_1", 5, 4000);
  meter.record(Direction::kReceived, "FeatureResponse", "agent_1", 6, 1000);
  meter.record(Direction::kReceived, "WorldState", "world", std::nullopt, 300);
  meter.record(Direction::kSent, "QueryRequest", "agent_1", 7, 10);  // evicts frame 5 (window 2)

  const TrafficSnapshot snap = meter.snapshot();
  EXPECT_EQ(snap.sum(Direction::kSent, "QueryRequest").payload_bytes, 160u);
  EXPECT_EQ(snap.sum(Direction::kSent, "QueryRequest", "agent_1").samples, 2u);
  EXPECT_EQ(snap.sum(Direction::kReceived).payload_bytes, 5300u);
  EXPECT_EQ(snap.sum(Direction::kReceived).overhead_bytes, 3u * 84);
  EXPECT_EQ(snap.per_frame.count(5), 0u);
  EXPECT_EQ(snap.sum_frame(6, Direction::kReceived).payload_bytes, 1000u);
  EXPECT_EQ(snap.sum_frame(7, Direction::kSent, "QueryRequest").payload_bytes, 10u);

  const nlohmann::json json = snap.to_json();
  EXPECT_EQ(json["totals"].size(), 4u);
  EXPECT_EQ(json["per_frame"]["6"][0]["payload_bytes"], 1000);
}

}  // namespace
}  // namespace actformer::accounting
