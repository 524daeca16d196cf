#include "recording/foxglove_ws/foxglove_protocol.h"

#include <limits>

#include <nlohmann/json.hpp>

namespace actformer::recording::ws_protocol {
namespace {

using nlohmann::json;

// Never throws on invalid UTF-8 (a client's text may carry some).
std::string dump(const json& value) { return value.dump(-1, ' ', false, json::error_handler_t::replace); }

void put_le(std::string& out, uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

// A JSON number that is a whole number in [0, 2^32).
bool read_u32(const json& value, uint32_t& out) {
  if (!value.is_number_unsigned()) return false;
  uint64_t wide = value.get<uint64_t>();
  if (wide > std::numeric_limits<uint32_t>::max()) return false;
  out = static_cast<uint32_t>(wide);
  return true;
}

// Client-chosen text echoed back, cut short so a status stays small.
std::string echoed(std::string_view text) {
  constexpr std::size_t kMax = 64;
  return "\"" + std::string(text.substr(0, kMax)) + (text.size() > kMax ? "...\"" : "\"");
}

RequestError malformed(std::string message) { return {StatusLevel::kError, std::move(message)}; }

std::variant<ClientRequest, RequestError> parse_subscribe(const json& message) {
  auto it = message.find("subscriptions");
  if (it == message.end() || !it->is_array()) return malformed("subscribe: \"subscriptions\" must be an array");
  SubscribeRequest request;
  for (const json& entry : *it) {
    SubscribeRequest::Entry e{};
    if (!entry.is_object() || !entry.contains("id") || !entry.contains("channelId") ||
        !read_u32(entry["id"], e.subscription_id) || !read_u32(entry["channelId"], e.channel_id)) {
      return malformed("subscribe: each subscription needs \"id\" and \"channelId\" as unsigned 32-bit numbers");
    }
    request.subscriptions.push_back(e);
  }
  return ClientRequest{std::move(request)};
}

std::variant<ClientRequest, RequestError> parse_unsubscribe(const json& message) {
  auto it = message.find("subscriptionIds");
  if (it == message.end() || !it->is_array()) return malformed("unsubscribe: \"subscriptionIds\" must be an array");
  UnsubscribeRequest request;
  for (const json& id : *it) {
    uint32_t value = 0;
    if (!read_u32(id, value)) return malformed("unsubscribe: each subscription id must be an unsigned 32-bit number");
    request.subscription_ids.push_back(value);
  }
  return ClientRequest{std::move(request)};
}

}  // namespace

std::string base64_encode(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    uint32_t n = (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8) | uint8_t(bytes[i + 2]);
    for (int shift = 18; shift >= 0; shift -= 6) out.push_back(kAlphabet[(n >> shift) & 63]);
  }
  std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    uint32_t n = uint8_t(bytes[i]) << 16;
    if (rest == 2) n |= uint8_t(bytes[i + 1]) << 8;
    out.push_back(kAlphabet[(n >> 18) & 63]);
    out.push_back(kAlphabet[(n >> 12) & 63]);
    out.push_back(rest == 2 ? kAlphabet[(n >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

std::string schema_for_wire(std::string_view schema_encoding, std::string_view data) {
  if (schema_encoding == "protobuf" || schema_encoding == "flatbuffer") return base64_encode(data);
  return std::string(data);
}

std::string server_info_json(std::string_view name, std::string_view session_id) {
  json info = {{"op", "serverInfo"},
               {"name", name},
               {"capabilities", json::array()},
               {"supportedEncodings", json::array()},
               {"metadata", json::object()},
               {"sessionId", session_id}};
  return dump(info);
}

std::string advertise_json(const std::vector<AdvertisedChannel>& channels) {
  json list = json::array();
  for (const AdvertisedChannel& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return dump({{"op", "advertise"}, {"channels", std::move(list)}});
}

std::string status_json(StatusLevel level, std::string_view message) {
  return dump({{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}});
}

std::string message_data_frame(uint32_t subscription_id, uint64_t log_time_ns, std::string_view payload) {
  std::string frame;
  frame.reserve(kMessageDataHeaderBytes + payload.size());
  frame.push_back(static_cast<char>(kMessageDataOpcode));
  put_le(frame, subscription_id, 4);
  put_le(frame, log_time_ns, 8);
  frame.append(payload);
  return frame;
}

std::variant<ClientRequest, RequestError> parse_client_text(std::string_view text) {
  json message = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (message.is_discarded()) return malformed("not valid JSON");
  if (!message.is_object()) return malformed("a message must be a JSON object");
  auto op = message.find("op");
  if (op == message.end() || !op->is_string()) return malformed("a message needs a string \"op\"");
  const std::string& name = op->get_ref<const std::string&>();
  if (name == "subscribe") return parse_subscribe(message);
  if (name == "unsubscribe") return parse_unsubscribe(message);
  return RequestError{StatusLevel::kWarning, "unsupported op " + echoed(name) + " (this server has no capabilities)"};
}

}  // namespace actformer::recording::ws_protocol
