// The fault injector's parts, without any transport: the spec text, the
// verdicts' rates and bounds from a seeded stream, the partition window,
// where a datagram's user payload is (against datagrams built by hand), and
// the payload checksum every topic type carries.

#include <gtest/gtest.h>

#include <cmath>

#include "common/pubsub/faults/fault_injector.h"
#include "common/pubsub/faults/rtps_payload.h"
#include "common/pubsub/faults/rtps_sender.h"
#include "common/pubsub/messages.h"

namespace actformer::pubsub {
namespace {

TEST(FaultSpec, ParsesEveryKeyAndRoundTrips) {
  auto spec = FaultSpec::parse("drop=0.1, delay_ms=20,jitter_ms=10,dup=0.01,corrupt=0.001,corrupt_any=0.0005,seed=7,peer=agent_2,peer=ego_0,"
                               "partition_at_s=3,partition_s=5,from=agent_1");
  ASSERT_TRUE(spec.is_ok()) << spec.status().message();
  EXPECT_DOUBLE_EQ(spec->drop, 0.1);
  EXPECT_DOUBLE_EQ(spec->delay_ms, 20);
  EXPECT_DOUBLE_EQ(spec->jitter_ms, 10);
  EXPECT_DOUBLE_EQ(spec->dup, 0.01);
  EXPECT_DOUBLE_EQ(spec->corrupt, 0.001);
  EXPECT_DOUBLE_EQ(spec->corrupt_any, 0.0005);
  EXPECT_DOUBLE_EQ(spec->partition_at_s, 3);
  EXPECT_DOUBLE_EQ(spec->partition_s, 5);
  EXPECT_EQ(spec->seed, 7u);
  EXPECT_TRUE(spec->applies_to("agent_2"));
  EXPECT_TRUE(spec->applies_to("ego_0"));
  EXPECT_FALSE(spec->applies_to("agent_1"));
  EXPECT_TRUE(spec->hits_datagrams_of("agent_1"));
  EXPECT_FALSE(spec->hits_datagrams_of("agent_2"));
  auto again = FaultSpec::parse(spec->to_string());
  ASSERT_TRUE(again.is_ok());
  EXPECT_EQ(again->to_string(), spec->to_string());
}

TEST(FaultSpec, EmptyMeansNoFaultsForAnyone) {
  auto spec = FaultSpec::parse("");
  ASSERT_TRUE(spec.is_ok());
  EXPECT_FALSE(spec->any());
  EXPECT_TRUE(spec->applies_to("world"));
}

TEST(FaultSpec, BadTextIsRefusedWithTheKeyNamed) {
  const std::pair<const char*, const char*> cases[] = {
      {"drop=1.5", "drop"},          {"drop=-0.1", "drop"},        {"drop=abc", "drop"},      {"delay_ms=nan", "delay_ms"},
      {"jitter_ms=1e9", "jitter_ms"}, {"loss=0.1", "unknown fault"}, {"drop", "needs a value"}, {"seed=-3", "seed"},
      {"peer=", "peer"},
  };
  for (const auto& [text, named] : cases) {
    auto spec = FaultSpec::parse(text);
    ASSERT_FALSE(spec.is_ok()) << text;
    EXPECT_NE(spec.status().message().find(named), std::string::npos) << text << ": " << spec.status().message();
  }
}

// Counts over n draws must fall within 5 standard deviations of n p.
void expect_rate(uint64_t count, int n, double p, const char* what) {
  const double sigma = std::sqrt(n * p * (1 - p));
  EXPECT_NEAR(static_cast<double>(count), n * p, 5 * sigma + 1) << what;
}

TEST(FaultInjector, DrawsEachFaultAtItsRateAndWithinItsBounds) {
  FaultSpec spec = *FaultSpec::parse("drop=0.1,dup=0.05,corrupt_any=0.02,delay_ms=20,jitter_ms=10,seed=3");
  FaultInjector injector(spec, "agent_1");
  const int n = 100000;
  const std::size_t size = 1400;
  const std::vector<uint8_t> datagram(size, 0);
  for (int i = 0; i < n; ++i) {
    const FaultInjector::Verdict v = injector.on_receive(datagram.data(), size);
    if (v.drop) {
      EXPECT_EQ(v.corrupt_at, SIZE_MAX);
      continue;
    }
    if (v.corrupt_at != SIZE_MAX) {
      EXPECT_LT(v.corrupt_at, size);
      EXPECT_NE(v.corrupt_xor, 0);  // the byte really changes
    }
    const double ms = std::chrono::duration<double, std::milli>(v.delay).count();
    EXPECT_GE(ms, 20.0);
    EXPECT_LT(ms, 30.0);
  }
  const FaultCounts c = injector.counts();
  EXPECT_EQ(c.received, static_cast<uint64_t>(n));
  expect_rate(c.dropped, n, 0.1, "dropped");
  const int kept = n - static_cast<int>(c.dropped);
  expect_rate(c.corrupted, kept, 0.02, "corrupted");
  expect_rate(c.duplicated, kept, 0.05, "duplicated");
  EXPECT_EQ(c.delayed, static_cast<uint64_t>(kept));
}

TEST(FaultInjector, SameSeedAndNodeGiveTheSameStreamOtherNodesAnother) {
  FaultSpec spec = *FaultSpec::parse("drop=0.5,seed=11");
  FaultInjector a(spec, "agent_1"), b(spec, "agent_1"), other(spec, "agent_2");
  int same = 0, differs = 0;
  for (int i = 0; i < 1000; ++i) {
    const uint8_t datagram[100] = {};
    const bool da = a.on_receive(datagram, 100).drop;
    same += da == b.on_receive(datagram, 100).drop;
    differs += da != other.on_receive(datagram, 100).drop;
  }
  EXPECT_EQ(same, 1000);
  EXPECT_GT(differs, 300);
}

TEST(FaultInjector, PartitionSwallowsBothDirectionsOnlyInsideItsWindow) {
  using Clock = FaultInjector::Clock;
  const Clock::time_point t0 = Clock::now();
  FaultInjector injector(*FaultSpec::parse("partition_at_s=2,partition_s=3"), "agent_2", t0);
  auto at = [&](double s) { return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); };
  const uint8_t datagram[10] = {};
  for (double s : {0.0, 1.99, 5.01, 9.0}) {
    EXPECT_FALSE(injector.on_receive(datagram, 10, at(s)).drop) << s;
    EXPECT_FALSE(injector.blocks_send(at(s))) << s;
  }
  for (double s : {2.0, 3.5, 4.99}) {
    EXPECT_TRUE(injector.on_receive(datagram, 10, at(s)).drop) << s;
    EXPECT_TRUE(injector.blocks_send(at(s))) << s;
  }
  EXPECT_EQ(injector.counts().partitioned_in, 3u);
  EXPECT_EQ(injector.counts().partitioned_out, 3u);
}

// An RTPS datagram built by hand, with the offsets of its parts known:
// little-endian submessages, as Fast DDS writes them.
struct Datagram {
  std::vector<uint8_t> bytes;
  std::vector<ByteRange> payloads;  // where the user payloads were put

  Datagram() {
    const char header[20] = {'R', 'T', 'P', 'S', 2, 3, 1, 15};
    bytes.assign(header, header + 20);
  }
  void u16(uint16_t v) { bytes.insert(bytes.end(), {static_cast<uint8_t>(v), static_cast<uint8_t>(v >> 8)}); }
  void zeros(std::size_t n) { bytes.insert(bytes.end(), n, 0); }
  // DATA (0x15) or DATA_FRAG (0x16) of a writer of entity kind `kind`,
  // with `qos_bytes` of inline QoS (one parameter, then the sentinel).
  void data(uint8_t id, uint8_t kind, std::size_t payload, std::size_t qos_bytes = 0) {
    const uint16_t to_qos = id == 0x15 ? 16 : 28;
    const std::size_t qos = qos_bytes ? 4 + qos_bytes + 4 : 0;
    bytes.insert(bytes.end(), {id, static_cast<uint8_t>(0x01 | 0x04 | (qos ? 0x02 : 0))});
    u16(static_cast<uint16_t>(4 + to_qos + qos + payload));
    u16(0);  // extraFlags
    u16(to_qos);
    zeros(4);  // readerId
    bytes.insert(bytes.end(), {0, 0, 1, kind});
    zeros(to_qos - 8);  // sequence number (and the fragment fields)
    if (qos) {
      u16(0x0070);
      u16(static_cast<uint16_t>(qos_bytes));
      zeros(qos_bytes);
      u16(0x0001);
      u16(0);
    }
    if (kind == 0x02 || kind == 0x03) payloads.push_back({bytes.size(), bytes.size() + payload});
    bytes.insert(bytes.end(), payload, 0xab);
  }
  void heartbeat() {
    bytes.insert(bytes.end(), {0x07, 0x01});
    u16(28);
    zeros(28);
  }
};

// A participant announcement (SPDP DATA(p)) from `prefix` naming `name`,
// little-endian as Fast DDS writes it, with its GUID and name parameters
// after another one; `sender` is the prefix in the RTPS header.
std::vector<uint8_t> spdp_announcement(uint8_t sender, uint8_t prefix, const std::string& name) {
  Datagram d;
  d.bytes[8] = sender;
  std::vector<uint8_t> params = {0x15, 0x00, 4, 0, 2, 3, 0, 0};  // PID_PROTOCOL_VERSION
  params.insert(params.end(), {0x50, 0x00, 16, 0});              // PID_PARTICIPANT_GUID
  for (int i = 0; i < 12; ++i) params.push_back(i == 0 ? prefix : 0);
  params.insert(params.end(), {0, 0, 1, 0xc1});
  const std::size_t padded = (4 + name.size() + 1 + 3) / 4 * 4;
  params.insert(params.end(), {0x62, 0x00, static_cast<uint8_t>(padded), 0});  // PID_ENTITY_NAME
  params.insert(params.end(), {static_cast<uint8_t>(name.size() + 1), 0, 0, 0});
  params.insert(params.end(), name.begin(), name.end());
  params.resize(params.size() + padded - 4 - name.size(), 0);
  params.insert(params.end(), {0x01, 0x00, 0, 0});  // sentinel
  d.bytes.insert(d.bytes.end(), {0x15, 0x05});
  d.u16(static_cast<uint16_t>(20 + 4 + params.size()));
  d.u16(0);
  d.u16(16);
  d.bytes.insert(d.bytes.end(), {0x00, 0x01, 0x00, 0xc7, 0x00, 0x01, 0x00, 0xc2});  // SPDP reader, writer
  d.zeros(8);
  d.bytes.insert(d.bytes.end(), {0x00, 0x03, 0x00, 0x00});  // PL_CDR_LE
  d.bytes.insert(d.bytes.end(), params.begin(), params.end());
  return d.bytes;
}

TEST(RtpsSender, ReadsTheSenderAndTheAnnouncedParticipant) {
  const std::vector<uint8_t> spdp = spdp_announcement(7, 9, "agent_2");
  ASSERT_TRUE(rtps_sender(spdp.data(), spdp.size()));
  EXPECT_EQ((*rtps_sender(spdp.data(), spdp.size()))[0], 7);
  const auto announced = announced_participant(spdp.data(), spdp.size());
  ASSERT_TRUE(announced);
  EXPECT_EQ(announced->name, "agent_2");
  EXPECT_EQ(announced->prefix[0], 9);  // from its GUID, not from the header (a relayed announcement)
  Datagram user;
  user.data(0x15, 0x02, 40);
  EXPECT_FALSE(announced_participant(user.bytes.data(), user.bytes.size()));
  for (std::size_t n = 0; n < spdp.size(); ++n) {  // every truncation: nothing, and no read past the end (ASan)
    const std::vector<uint8_t> cut(spdp.begin(), spdp.begin() + static_cast<long>(n));
    EXPECT_FALSE(announced_participant(cut.data(), cut.size())) << n;
  }
}

TEST(FaultInjector, FromHitsOnlyTheNamedSendersDatagrams) {
  FaultInjector injector(*FaultSpec::parse("from=agent_2,partition_at_s=0,partition_s=1000"), "ego_0");
  Datagram unknown;  // a sender not announced yet: spared
  unknown.data(0x15, 0x02, 40);
  EXPECT_FALSE(injector.on_receive(unknown.bytes.data(), unknown.bytes.size()).drop);
  const std::vector<uint8_t> agent2 = spdp_announcement(5, 5, "agent_2"), agent1 = spdp_announcement(6, 6, "agent_1");
  EXPECT_TRUE(injector.on_receive(agent2.data(), agent2.size()).drop);  // its discovery included
  EXPECT_FALSE(injector.on_receive(agent1.data(), agent1.size()).drop);
  Datagram from2, from1;
  from2.bytes[8] = 5;
  from1.bytes[8] = 6;
  from2.data(0x15, 0x02, 40);
  from1.data(0x15, 0x02, 40);
  EXPECT_TRUE(injector.on_receive(from2.bytes.data(), from2.bytes.size()).drop);
  EXPECT_FALSE(injector.on_receive(from1.bytes.data(), from1.bytes.size()).drop);
  EXPECT_FALSE(injector.blocks_send());  // we still speak: only hearing agent_2 is cut
  EXPECT_EQ(injector.counts().partitioned_in, 2u);
  EXPECT_EQ(injector.counts().spared, 3u);
}

TEST(RtpsPayload, FindsTheUserPayloadsAndNothingElse) {
  Datagram d;
  d.heartbeat();
  d.data(0x15, 0x02, 100);          // a user sample
  d.data(0x15, 0xc2, 60);           // discovery (builtin writer): not user data
  d.data(0x16, 0x03, 300, 8);       // a user fragment with inline QoS
  d.heartbeat();
  const std::vector<ByteRange> found = user_payload_ranges(d.bytes.data(), d.bytes.size());
  ASSERT_EQ(found.size(), d.payloads.size());
  for (std::size_t i = 0; i < found.size(); ++i) {
    EXPECT_EQ(found[i].begin, d.payloads[i].begin) << i;
    EXPECT_EQ(found[i].end, d.payloads[i].end) << i;
  }
  // Every truncation: no read past the end (ASan), only ranges inside.
  for (std::size_t n = 0; n < d.bytes.size(); ++n) {
    const std::vector<uint8_t> cut(d.bytes.begin(), d.bytes.begin() + static_cast<long>(n));
    for (const ByteRange& r : user_payload_ranges(cut.data(), cut.size())) EXPECT_LE(r.end, n);
  }
  const uint8_t not_rtps[24] = {'R', 'T', 'P', 'X'};
  EXPECT_TRUE(user_payload_ranges(not_rtps, sizeof not_rtps).empty());
}

TEST(FaultInjector, CorruptFlipsOnlyUserPayloadBytes) {
  Datagram user, discovery;
  user.data(0x15, 0x02, 200);
  user.heartbeat();
  discovery.data(0x15, 0xc2, 200);
  FaultInjector injector(*FaultSpec::parse("corrupt=1,seed=4"), "ego_0");
  for (int i = 0; i < 2000; ++i) {
    const FaultInjector::Verdict v = injector.on_receive(user.bytes.data(), user.bytes.size());
    ASSERT_GE(v.corrupt_at, user.payloads[0].begin);
    ASSERT_LT(v.corrupt_at, user.payloads[0].end);
    EXPECT_EQ(injector.on_receive(discovery.bytes.data(), discovery.bytes.size()).corrupt_at, SIZE_MAX);
  }
  EXPECT_EQ(injector.counts().corrupted, 2000u) << "a datagram left intact was counted";
}

msg::AgentPose some_pose() {
  msg::AgentPose pose;
  pose.agent_id(3);
  pose.frame_id(41);
  msg::CameraInfo cam;
  cam.name("CAM_FRONT");
  cam.width(1600);
  pose.cameras({cam, cam});
  return pose;
}

TEST(PayloadChecksum, EveryFlippedByteIsCaughtAndCounted) {
  const TypeSupport& type = type_support<msg::AgentPose>();
  const msg::AgentPose pose = some_pose();
  const std::vector<uint8_t> bytes = type.serialize(&pose);
  ASSERT_GE(bytes.size(), 8u);
  msg::AgentPose decoded;
  ASSERT_TRUE(type.deserialize(bytes.data(), bytes.size(), &decoded));
  EXPECT_EQ(decoded.frame_id(), 41u);
  const uint64_t corrupt_before = type.corrupt_samples();
  int accepted = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::vector<uint8_t> bad = bytes;
    bad[i] ^= 0x20;
    accepted += type.deserialize(bad.data(), bad.size(), &decoded);
  }
  EXPECT_EQ(accepted, 0) << "a corrupted sample was decoded";
  EXPECT_GE(type.corrupt_samples() - corrupt_before, bytes.size() - 8);  // header flips may fail parsing instead
}

TEST(PayloadChecksum, ZeroMeansNotComputedAndIsAccepted) {
  const TypeSupport& type = type_support<msg::FeatureResponse>();
  msg::FeatureResponse response;
  response.request_id(9);
  std::vector<uint8_t> bytes = type.serialize(&response);
  std::fill(bytes.end() - 4, bytes.end(), 0);  // a peer that does not compute checksums
  bytes[4] ^= 1;                               // so this change goes unnoticed
  msg::FeatureResponse decoded;
  ASSERT_TRUE(type.deserialize(bytes.data(), bytes.size(), &decoded));
  EXPECT_EQ(decoded.request_id(), 8u);
}

}  // namespace
}  // namespace actformer::pubsub
