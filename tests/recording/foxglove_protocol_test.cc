// The Foxglove WebSocket protocol's messages without sockets: what the
// server sends byte for byte, what it makes of a client's text, and the
// per-client session (subscriptions, drop-oldest queue).

#include "recording/foxglove_ws/foxglove_protocol.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "recording/foxglove_ws/client_session.h"
#include "recording/foxglove_ws/drop_oldest_queue.h"
#include "tests/recording/ws_test_client.h"

namespace actformer::recording {
namespace {

using nlohmann::json;
namespace fg = ws_protocol;

TEST(FoxgloveProtocol, Base64MatchesRfc4648Vectors) {
  EXPECT_EQ(fg::base64_encode(""), "");
  EXPECT_EQ(fg::base64_encode("f"), "Zg==");
  EXPECT_EQ(fg::base64_encode("fo"), "Zm8=");
  EXPECT_EQ(fg::base64_encode("foo"), "Zm9v");
  EXPECT_EQ(fg::base64_encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(fg::base64_encode(std::string("\xff\x00\xfe", 3)), "/wD+");
  EXPECT_EQ(fg::schema_for_wire("protobuf", "foo"), "Zm9v");
  EXPECT_EQ(fg::schema_for_wire("jsonschema", "{}"), "{}");
}

TEST(FoxgloveProtocol, MessageDataFrameIsLittleEndian) {
  std::string frame = fg::message_data_frame(0x04030201u, 0x0807060504030201ull, "hi");
  ASSERT_EQ(frame.size(), fg::kMessageDataHeaderBytes + 2);
  EXPECT_EQ(frame, std::string("\x01\x01\x02\x03\x04\x01\x02\x03\x04\x05\x06\x07\x08hi", 15));
  auto parsed = testing::parse_data_frame(frame);
  ASSERT_TRUE(parsed);
  EXPECT_EQ(parsed->subscription_id, 0x04030201u);
  EXPECT_EQ(parsed->log_time_ns, 0x0807060504030201ull);
}

TEST(FoxgloveProtocol, ServerTextsAreTheSpecsShapes) {
  json status = json::parse(fg::status_json(fg::StatusLevel::kWarning, "careful"));
  EXPECT_EQ(status, (json{{"op", "status"}, {"level", 1}, {"message", "careful"}}));
  json empty = json::parse(fg::advertise_json({}));
  EXPECT_EQ(empty, (json{{"op", "advertise"}, {"channels", json::array()}}));
  json info = json::parse(fg::server_info_json("n", "s"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["sessionId"], "s");
}

TEST(FoxgloveProtocol, ParsesSubscribeAndUnsubscribe) {
  auto sub = fg::parse_client_text(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":1,"channelId":5}]})");
  ASSERT_TRUE(std::holds_alternative<fg::ClientRequest>(sub));
  const auto& s = std::get<fg::SubscribeRequest>(std::get<fg::ClientRequest>(sub));
  ASSERT_EQ(s.subscriptions.size(), 2u);
  EXPECT_EQ(s.subscriptions[1].subscription_id, 1u);
  EXPECT_EQ(s.subscriptions[1].channel_id, 5u);
  auto unsub = fg::parse_client_text(R"({"op":"unsubscribe","subscriptionIds":[0,1]})");
  ASSERT_TRUE(std::holds_alternative<fg::ClientRequest>(unsub));
  EXPECT_EQ(std::get<fg::UnsubscribeRequest>(std::get<fg::ClientRequest>(unsub)).subscription_ids.size(), 2u);
}

TEST(FoxgloveProtocol, RefusesWhatIsNotARequestWithoutThrowing) {
  for (std::string text : {std::string("\xff\xfe"), std::string("{\"op\":\"\xc3\x28\"}"), std::string("1e999999"),
                           std::string(30000, '{'), std::string("{\"op\":\"subscribe\",\"subscriptions\":[1.5]}")}) {
    auto result = fg::parse_client_text(text);
    ASSERT_TRUE(std::holds_alternative<fg::RequestError>(result)) << text.substr(0, 40);
    EXPECT_EQ(std::get<fg::RequestError>(result).level, fg::StatusLevel::kError);
  }
  auto unknown = fg::parse_client_text(R"({"op":")" + std::string(500, 'x') + R"("})");
  ASSERT_TRUE(std::holds_alternative<fg::RequestError>(unknown));
  EXPECT_EQ(std::get<fg::RequestError>(unknown).level, fg::StatusLevel::kWarning);
  EXPECT_LT(std::get<fg::RequestError>(unknown).message.size(), 200u);  // the op is cut short
}

TEST(DropOldestQueue, DropsTheOldestWhenFull) {
  DropOldestQueue<int> queue(2);
  EXPECT_FALSE(queue.push(1));
  EXPECT_FALSE(queue.push(2));
  EXPECT_TRUE(queue.push(3));
  EXPECT_EQ(queue.size(), 2u);
  EXPECT_EQ(queue.pop(), 2);
  EXPECT_EQ(queue.erase_if([](int v) { return v == 3; }), 1u);
  EXPECT_FALSE(queue.pop().has_value());
  DropOldestQueue<int> none(0);
  EXPECT_TRUE(none.push(1));
  EXPECT_TRUE(none.empty());
}

TEST(ClientSession, SubscribesQueuesAndForgetsOnUnsubscribe) {
  ClientSession session(1, "peer", 2);
  auto exists = [](uint32_t id) { return id == 4 || id == 5; };
  EXPECT_FALSE(session.subscribe({{{10, 4}}}, exists).has_value());
  auto refused = session.subscribe({{{10, 5}, {11, 4}, {12, 99}, {13, 5}}}, exists);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->level, fg::StatusLevel::kError);
  EXPECT_NE(refused->message.find("3 of 4 refused"), std::string::npos) << refused->message;
  EXPECT_EQ(session.subscriptions(), 2u);

  EXPECT_FALSE(session.enqueue(6, 1, "nobody"));
  EXPECT_TRUE(session.enqueue(4, 1, "a"));
  EXPECT_TRUE(session.enqueue(4, 2, "b"));
  EXPECT_TRUE(session.enqueue(4, 3, "c"));
  EXPECT_EQ(session.dropped(), 1u);
  EXPECT_EQ(session.queued(), 2u);
  EXPECT_EQ(testing::parse_data_frame(*session.take_frame())->log_time_ns, 2u);
  EXPECT_EQ(session.sent(), 1u);

  EXPECT_FALSE(session.unsubscribe({{10}}).has_value());
  EXPECT_EQ(session.queued(), 0u);  // its frame still waiting is gone
  auto unknown = session.unsubscribe({{10}});
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->level, fg::StatusLevel::kWarning);
}

TEST(ClientSession, CapsItsSubscriptions) {
  ClientSession session(1, "peer", 1);
  fg::SubscribeRequest many;
  for (uint32_t i = 0; i <= ClientSession::kMaxSubscriptions; ++i) many.subscriptions.push_back({i, i + 1});
  auto refused = session.subscribe(many, [](uint32_t) { return true; });
  ASSERT_TRUE(refused);
  EXPECT_EQ(session.subscriptions(), ClientSession::kMaxSubscriptions);
}

}  // namespace
}  // namespace actformer::recording
