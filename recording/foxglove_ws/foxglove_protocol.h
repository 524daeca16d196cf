#pragma once
// The messages of the Foxglove WebSocket protocol (subprotocol
// "foxglove.websocket.v1") that FoxgloveServer speaks, as plain functions:
// the JSON texts and the binary frame the server sends, and the client's
// JSON requests it understands (subscribe, unsubscribe). No sockets here.
//
// Parsing never throws and accepts any bytes: whatever is not a
// well-formed request comes back as a RequestError whose message is fit
// to be sent back to the client in a `status` message.

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace actformer::recording::ws_protocol {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";
inline constexpr uint8_t kMessageDataOpcode = 0x01;
// opcode + uint32 subscription id + uint64 timestamp.
inline constexpr std::size_t kMessageDataHeaderBytes = 1 + 4 + 8;

// The `level` of a status message.
enum class StatusLevel : int { kInfo = 0, kWarning = 1, kError = 2 };

// One channel as an `advertise` entry. `schema` is already in its wire
// form (see schema_for_wire).
struct AdvertisedChannel {
  uint16_t id = 0;
  std::string topic;
  std::string encoding;
  std::string schema_name;
  std::string schema;
  std::string schema_encoding;
};

// Binary schema encodings (protobuf's FileDescriptorSet, flatbuffer's
// bfbs) travel as base64; text ones (jsonschema, ros2msg, ...) as they are.
std::string schema_for_wire(std::string_view schema_encoding, std::string_view data);
std::string base64_encode(std::string_view bytes);

// {"op":"serverInfo", name, capabilities [], supportedEncodings [],
// metadata {}, sessionId}.
std::string server_info_json(std::string_view name, std::string_view session_id);
// {"op":"advertise","channels":[...]}; an empty list is valid.
std::string advertise_json(const std::vector<AdvertisedChannel>& channels);
// {"op":"status","level":L,"message":M}.
std::string status_json(StatusLevel level, std::string_view message);
// The Message Data frame: 0x01, subscription id (u32 LE), timestamp in
// ns (u64 LE), payload.
std::string message_data_frame(uint32_t subscription_id, uint64_t log_time_ns, std::string_view payload);

// A client request. Ids are range-checked (uint32) but not looked up.
struct SubscribeRequest {
  struct Entry {
    uint32_t subscription_id;
    uint32_t channel_id;
  };
  std::vector<Entry> subscriptions;
};
struct UnsubscribeRequest {
  std::vector<uint32_t> subscription_ids;
};
using ClientRequest = std::variant<SubscribeRequest, UnsubscribeRequest>;

// What was wrong with a text the client sent.
struct RequestError {
  StatusLevel level;  // kError: malformed; kWarning: an op this server does not support
  std::string message;
};

// Parses a client's text message: a request, or the RequestError to
// answer with.
std::variant<ClientRequest, RequestError> parse_client_text(std::string_view text);

}  // namespace actformer::recording::ws_protocol
