// Two real processes exchange a 4 MB FeatureResponse over Fast DDS, once
// over shared memory and once UDP-only. Delivery must be byte-exact and the
// payload bytes each side accounted must equal the type's serialized size
// (measured here by serializing the same sample).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <nlohmann/json.hpp>

#include "actformer/msg/queryPubSubTypes.h"
#include "common/process/child_process.h"
#include "sim_harness/link_check/link_check.h"

namespace actformer {
namespace {

constexpr std::size_t kPayloadBytes = 4u << 20;

std::vector<char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::size_t serialized_length(msg::FeatureResponse sample) {
  msg::FeatureResponsePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return payload.length;
}

uint64_t accounted(const nlohmann::json& report, const std::string& direction) {
  uint64_t bytes = 0;
  for (const auto& entry : report["traffic"]["totals"]) {
    if (entry["direction"] == direction && entry["topic"] == "LinkCheck") bytes += entry["payload_bytes"].get<uint64_t>();
  }
  return bytes;
}

void exchange(const std::string& transport, int domain) {
  const std::string dir = ::testing::TempDir() + "/dds_exchange_" + transport;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const uint64_t seed = 99;
  auto args = [&](const std::string& role) {
    return std::vector<std::string>{ACTFORMER_LINK_CHECK, role, "--transport", transport, "--domain",
                                    std::to_string(domain), "--bytes", std::to_string(kPayloadBytes), "--seed",
                                    std::to_string(seed), "--timeout", "30", "--report", dir + "/" + role + ".json",
                                    "--payload-out", dir + "/" + role + ".payload"};
  };
  auto receiver = process::ChildProcess::spawn(args("recv"), dir + "/recv.log");
  ASSERT_TRUE(receiver.is_ok()) << receiver.status().to_string();
  auto sender = process::ChildProcess::spawn(args("send"), dir + "/send.log");
  ASSERT_TRUE(sender.is_ok()) << sender.status().to_string();
  EXPECT_EQ(sender->wait_for(std::chrono::seconds(60)), 0) << "see " << dir << "/send.log";
  EXPECT_EQ(receiver->wait_for(std::chrono::seconds(60)), 0) << "see " << dir << "/recv.log";

  const std::vector<char> sent = read_bytes(dir + "/send.payload"), received = read_bytes(dir + "/recv.payload");
  ASSERT_EQ(sent.size(), kPayloadBytes);
  ASSERT_EQ(received.size(), kPayloadBytes);
  EXPECT_TRUE(sent == received) << "payload differs after transport";

  const std::size_t size = serialized_length(link_check::make_probe_response(kPayloadBytes, seed));
  const nlohmann::json send_report = read_json(dir + "/send.json"), recv_report = read_json(dir + "/recv.json");
  EXPECT_EQ(send_report["transport"], transport);
  EXPECT_EQ(send_report["serialized_size"], size);
  EXPECT_EQ(recv_report["serialized_size"], size);
  EXPECT_EQ(accounted(send_report, "sent"), size);
  EXPECT_EQ(accounted(recv_report, "received"), size);
}

TEST(DdsExchange, FourMegabytesOverSharedMemory) { exchange("shm", 41); }
TEST(DdsExchange, FourMegabytesOverUdpOnly) { exchange("udp", 42); }

}  // namespace
}  // namespace actformer
