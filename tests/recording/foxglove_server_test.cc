// FoxgloveServer over real sockets on loopback: the handshake, what a
// client is sent, subscriptions, hostile clients and a client that stops
// reading. Counters are asserted, never timings.

#include "recording/foxglove_ws/foxglove_server.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "recording/foxglove_ws/foxglove_protocol.h"
#include "tests/recording/ws_test_client.h"

namespace actformer::recording {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;
using testing::eventually;
using testing::StalledClient;
using testing::WsTestClient;

const std::vector<std::string> kFoxglove = {"foxglove.websocket.v1"};

Channel channel(const std::string& topic) {
  // Any bytes do as a schema here: the server only base64s them.
  return {topic, "protobuf", {"google.protobuf.Timestamp", "protobuf", std::string("\x0a\x03\x00\xff\x01", 5)}};
}

std::unique_ptr<FoxgloveServer> start_server(std::size_t queue_messages = 256) {
  FoxgloveServerOptions options;
  options.queue_messages = queue_messages;
  auto server = FoxgloveServer::start(options);
  EXPECT_TRUE(server.is_ok()) << server.status().to_string();
  return server.is_ok() ? std::move(server).value() : nullptr;
}

// Connects and takes serverInfo and the first advertise.
std::unique_ptr<WsTestClient> connect_ready(const FoxgloveServer& server) {
  auto client = WsTestClient::connect(server.port(), kFoxglove);
  EXPECT_TRUE(client->is_open());
  EXPECT_TRUE(client->next_text().has_value());  // serverInfo
  EXPECT_TRUE(client->next_text().has_value());  // advertise
  return client;
}

json next_json(WsTestClient& client) {
  auto text = client.next_text();
  return text ? json::parse(*text, nullptr, false) : json();
}

// Waits until the only client holds `n` subscriptions.
bool subscriptions_become(const FoxgloveServer& server, std::size_t n) {
  return eventually([&] {
    auto c = server.counters();
    return c.clients.size() == 1 && c.clients[0].subscriptions == n;
  });
}

std::string subscribe(uint32_t id, uint32_t channel_id) {
  return json{{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channel_id}}}}}.dump();
}

TEST(FoxgloveServer, StartReportsBadArgumentsAndBusyPorts) {
  FoxgloveServerOptions bad_host;
  bad_host.host = "not-an-address";
  auto refused = FoxgloveServer::start(bad_host);
  ASSERT_FALSE(refused.is_ok());
  EXPECT_EQ(refused.status().code(), ErrorCode::kInvalidArgument);

  FoxgloveServerOptions no_queue;
  no_queue.queue_messages = 0;
  EXPECT_EQ(FoxgloveServer::start(no_queue).status().code(), ErrorCode::kInvalidArgument);

  auto first = start_server();
  ASSERT_TRUE(first);
  EXPECT_NE(first->port(), 0);
  FoxgloveServerOptions same_port;
  same_port.port = first->port();
  auto second = FoxgloveServer::start(same_port);
  ASSERT_FALSE(second.is_ok());
  EXPECT_EQ(second.status().code(), ErrorCode::kTransport) << second.status().to_string();
}

TEST(FoxgloveServer, AddChannelRefusesWhatTheSinkContractRefuses) {
  auto server = start_server();
  ASSERT_TRUE(server);
  EXPECT_FALSE(server->add_channel(channel("")).is_ok());
  Channel odd = channel("/odd");
  odd.message_encoding = "morse";
  EXPECT_FALSE(odd.topic.empty());
  EXPECT_FALSE(server->add_channel(odd).is_ok());
  auto id = server->add_channel(channel("/a"));
  ASSERT_TRUE(id.is_ok());
  EXPECT_EQ(*id, 1);
  EXPECT_FALSE(server->add_channel(channel("/a")).is_ok());
  EXPECT_EQ(server->write(2, 1, "x").code(), ErrorCode::kNotFound);
  EXPECT_TRUE(server->write(1, 1, "nobody listens").is_ok());
}

TEST(FoxgloveServer, HandshakeNeedsTheFoxgloveSubprotocol) {
  auto server = start_server();
  ASSERT_TRUE(server);
  auto none = WsTestClient::connect(server->port(), {});
  EXPECT_FALSE(none->is_open());
  EXPECT_EQ(none->http_status(), 400);
  auto other = WsTestClient::connect(server->port(), {"some.other.v1"});
  EXPECT_FALSE(other->is_open());
  EXPECT_EQ(server->counters().handshakes_refused, 2u);

  auto good = WsTestClient::connect(server->port(), {"some.other.v1", "foxglove.websocket.v1"});
  ASSERT_TRUE(good->is_open());
  EXPECT_EQ(good->http_status(), 101);
  EXPECT_EQ(good->subprotocol(), "foxglove.websocket.v1");
  EXPECT_TRUE(eventually([&] { return server->counters().clients_connected == 1; }));
}

TEST(FoxgloveServer, SendsServerInfoThenAdvertiseThenNewChannels) {
  auto server = start_server();
  ASSERT_TRUE(server);
  Channel a = channel("/a");
  ASSERT_TRUE(server->add_channel(a).is_ok());
  ASSERT_TRUE(server->add_channel(channel("/b")).is_ok());
  auto client = WsTestClient::connect(server->port(), kFoxglove);
  ASSERT_TRUE(client->is_open());

  json info = next_json(*client);
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "actformer-dds");
  EXPECT_EQ(info["capabilities"], json::array());
  EXPECT_EQ(info["supportedEncodings"], json::array());
  EXPECT_EQ(info["metadata"], json::object());
  EXPECT_TRUE(info["sessionId"].is_string());

  json advertise = next_json(*client);
  ASSERT_EQ(advertise["op"], "advertise");
  ASSERT_EQ(advertise["channels"].size(), 2u);
  const json& first = advertise["channels"][0];
  EXPECT_EQ(first["id"], 1);
  EXPECT_EQ(first["topic"], "/a");
  EXPECT_EQ(first["encoding"], "protobuf");
  EXPECT_EQ(first["schemaName"], "google.protobuf.Timestamp");
  EXPECT_EQ(first["schemaEncoding"], "protobuf");
  EXPECT_EQ(first["schema"], ws_protocol::base64_encode(a.schema.data));
  EXPECT_EQ(advertise["channels"][1]["topic"], "/b");

  ASSERT_TRUE(server->add_channel(channel("/c")).is_ok());
  json later = next_json(*client);
  ASSERT_EQ(later["op"], "advertise");
  ASSERT_EQ(later["channels"].size(), 1u);
  EXPECT_EQ(later["channels"][0]["topic"], "/c");
  EXPECT_EQ(later["channels"][0]["id"], 3);
}

TEST(FoxgloveServer, SubscribedClientGetsMessageDataFrames) {
  auto server = start_server();
  ASSERT_TRUE(server);
  uint16_t a = *server->add_channel(channel("/a"));
  uint16_t b = *server->add_channel(channel("/b"));
  auto client = connect_ready(*server);
  client->send_text(subscribe(7, b));
  ASSERT_TRUE(subscriptions_become(*server, 1));

  const uint64_t t0 = 1'700'000'000'123'456'789ull;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(server->write(b, t0 + i, "payload-" + std::to_string(i)).is_ok());
  ASSERT_TRUE(server->write(a, t0, "not subscribed").is_ok());
  ASSERT_TRUE(server->write(b, t0 + 99, std::string("bin\0ary", 7)).is_ok());
  for (int i = 0; i < 3; ++i) {
    auto frame = client->next_frame();
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->subscription_id, 7u);
    EXPECT_EQ(frame->log_time_ns, t0 + i);
    EXPECT_EQ(frame->payload, "payload-" + std::to_string(i));
  }
  auto last = client->next_frame();  // the one on /a never came between
  ASSERT_TRUE(last);
  EXPECT_EQ(last->log_time_ns, t0 + 99);
  EXPECT_EQ(last->payload, std::string("bin\0ary", 7));
  EXPECT_TRUE(eventually([&] { return server->counters().messages_sent == 4; }));
  EXPECT_EQ(server->counters().messages_dropped, 0u);
}

TEST(FoxgloveServer, WantsAChannelWhileAClientSubscribesToIt) {
  auto server = start_server();
  ASSERT_TRUE(server);
  uint16_t a = *server->add_channel(channel("/a"));
  uint16_t b = *server->add_channel(channel("/b"));
  EXPECT_FALSE(server->wants(a)) << "nobody is connected";
  auto client = connect_ready(*server);
  EXPECT_FALSE(server->wants(a)) << "connected, not subscribed";
  client->send_text(subscribe(1, a));
  ASSERT_TRUE(subscriptions_become(*server, 1));
  EXPECT_TRUE(server->wants(a));
  EXPECT_FALSE(server->wants(b));
  EXPECT_FALSE(server->wants(99)) << "no such channel";
  client->send_text(json{{"op", "unsubscribe"}, {"subscriptionIds", {1}}}.dump());
  ASSERT_TRUE(subscriptions_become(*server, 0));
  EXPECT_FALSE(server->wants(a));
}

TEST(FoxgloveServer, UnsubscribeStopsFrames) {
  auto server = start_server();
  ASSERT_TRUE(server);
  uint16_t a = *server->add_channel(channel("/a"));
  uint16_t b = *server->add_channel(channel("/b"));
  auto client = connect_ready(*server);
  client->send_text(subscribe(1, a));
  client->send_text(subscribe(2, b));
  ASSERT_TRUE(subscriptions_become(*server, 2));
  ASSERT_TRUE(server->write(a, 10, "a").is_ok());
  ASSERT_EQ(client->next_frame()->subscription_id, 1u);

  client->send_text(json{{"op", "unsubscribe"}, {"subscriptionIds", {1}}}.dump());
  ASSERT_TRUE(subscriptions_become(*server, 1));
  ASSERT_TRUE(server->write(a, 11, "a again").is_ok());
  ASSERT_TRUE(server->write(b, 12, "b").is_ok());
  auto frame = client->next_frame();
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->subscription_id, 2u);
  EXPECT_EQ(frame->log_time_ns, 12u);
  EXPECT_EQ(server->counters().protocol_errors, 0u);
}

TEST(FoxgloveServer, HostileRequestsGetAStatusAndACount) {
  auto server = start_server();
  ASSERT_TRUE(server);
  ASSERT_TRUE(server->add_channel(channel("/a")).is_ok());
  auto client = connect_ready(*server);
  client->send_text(subscribe(5, 1));
  ASSERT_TRUE(subscriptions_become(*server, 1));

  const std::vector<std::pair<std::string, int>> hostile = {
      {"not json", 2},
      {"[1,2,3]", 2},
      {"{}", 2},
      {R"({"op":42})", 2},
      {R"({"op":"subscribe"})", 2},
      {R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})", 2},
      {R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":"1"}]})", 2},
      {R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})", 2},
      {R"({"op":"subscribe","subscriptions":[{"id":9,"channelId":999}]})", 1},
      {R"({"op":"subscribe","subscriptions":[{"id":5,"channelId":1}]})", 2},  // id in use
      {R"({"op":"subscribe","subscriptions":[{"id":6,"channelId":1}]})", 2},  // channel subscribed
      {R"({"op":"unsubscribe","subscriptionIds":[77]})", 1},
      {R"({"op":"unsubscribe","subscriptionIds":"all"})", 2},
      {R"({"op":"getParameters","parameterNames":[]})", 1},
      {R"({"op":"\udc00"})", 2},                              // a lone surrogate
      {std::string(20000, '[') + std::string(20000, ']'), 2},  // deep, but no op
  };
  for (const auto& [text, level] : hostile) {
    client->send_text(text);
    json status = next_json(*client);
    ASSERT_EQ(status["op"], "status") << text.substr(0, 80);
    EXPECT_EQ(status["level"], level) << text.substr(0, 80) << " -> " << status["message"];
    EXPECT_FALSE(status["message"].get<std::string>().empty());
  }
  client->send_binary(std::string("\x01\x00\x00\x00\x00hello", 10));
  EXPECT_EQ(next_json(*client)["level"], 2);

  auto c = server->counters();
  EXPECT_EQ(c.protocol_errors, hostile.size() + 1);
  ASSERT_EQ(c.clients.size(), 1u);
  EXPECT_EQ(c.clients[0].protocol_errors, hostile.size() + 1);
  EXPECT_EQ(c.clients[0].subscriptions, 1u);  // still the one good subscription
  EXPECT_TRUE(client->is_open());

  // Over the message size cap: the connection is closed, the server goes on.
  client->send_text(R"({"op":"subscribe","subscriptions":[)" + std::string(70 * 1024, ' ') + "]}");
  EXPECT_TRUE(eventually([&] { return client->is_closed(); }));
  EXPECT_TRUE(eventually([&] { return server->counters().clients_connected == 0; }));
  auto again = connect_ready(*server);
  EXPECT_TRUE(again->is_open());
}

TEST(FoxgloveServer, StalledClientOnlyCostsDrops) {
  constexpr std::size_t kQueue = 8;
  constexpr int kWrites = 1500;
  std::unique_ptr<StalledClient> stalled;  // declared first: outlives the server, whose shutdown must not hang on it
  auto server = start_server(kQueue);
  ASSERT_TRUE(server);
  uint16_t id = *server->add_channel(channel("/big"));
  stalled = StalledClient::connect(server->port());
  ASSERT_TRUE(stalled);
  ASSERT_TRUE(stalled->send_text(subscribe(1, id)));
  ASSERT_TRUE(subscriptions_become(*server, 1));
  auto healthy = connect_ready(*server);
  healthy->send_text(subscribe(3, id));
  ASSERT_TRUE(eventually([&] { return server->counters().clients.size() == 2; }));
  ASSERT_TRUE(eventually([&] {
    auto c = server->counters();
    return c.clients[0].subscriptions == 1 && c.clients[1].subscriptions == 1;
  }));

  const std::string payload(64 * 1024, 'x');
  for (int i = 1; i <= kWrites; ++i) {
    ASSERT_TRUE(server->write(id, static_cast<uint64_t>(i), payload).is_ok());
    // The healthy client keeps up: it takes each message before the next.
    auto frame = healthy->next_frame();
    ASSERT_TRUE(frame) << "message " << i;
    ASSERT_EQ(frame->log_time_ns, static_cast<uint64_t>(i));
    if (i % 100 == 0) {
      for (const auto& client : server->counters().clients) ASSERT_LE(client.queued, kQueue);
    }
  }

  auto c = server->counters();
  ASSERT_EQ(c.clients.size(), 2u);
  std::sort(c.clients.begin(), c.clients.end(), [](const auto& x, const auto& y) { return x.client_id < y.client_id; });
  const FoxgloveClientCounters& slow = c.clients[0];  // connected first
  const FoxgloveClientCounters& fine = c.clients[1];
  RecordProperty("stalled_sent", std::to_string(slow.messages_sent));
  RecordProperty("stalled_dropped", std::to_string(slow.messages_dropped));
  EXPECT_EQ(fine.messages_sent, static_cast<uint64_t>(kWrites));
  EXPECT_EQ(fine.messages_dropped, 0u);
  EXPECT_LE(slow.queued, kQueue);
  EXPECT_EQ(slow.messages_sent + slow.messages_dropped + slow.queued, static_cast<uint64_t>(kWrites));
  // What the kernel buffers takes a few megabytes at most; the rest is dropped.
  EXPECT_LT(slow.messages_sent, static_cast<uint64_t>(kWrites / 4));
  EXPECT_GT(slow.messages_dropped, static_cast<uint64_t>(kWrites / 2));
  EXPECT_EQ(c.messages_dropped, slow.messages_dropped);
  server.reset();  // closes, without waiting on the stalled client for long
  SUCCEED();
}

}  // namespace
}  // namespace actformer::recording
