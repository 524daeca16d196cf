// The live view's client requests (recording/foxglove_ws: what a viewer on
// the network may send) on arbitrary text: parsing never throws, and what
// every refusal says why, and an accepted request holds no more entries
// than the text could spell (so nothing is invented or grows unbounded).

#include <cstdlib>
#include <string_view>

#include "recording/foxglove_ws/foxglove_protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace ws = actformer::recording::ws_protocol;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto parsed = ws::parse_client_text(text);
  if (const auto* error = std::get_if<ws::RequestError>(&parsed)) {
    if (error->message.empty()) std::abort();  // every refusal says why
    return 0;
  }
  const auto& request = std::get<ws::ClientRequest>(parsed);
  const std::size_t entries = std::holds_alternative<ws::SubscribeRequest>(request)
                                  ? std::get<ws::SubscribeRequest>(request).subscriptions.size()
                                  : std::get<ws::UnsubscribeRequest>(request).subscription_ids.size();
  if (entries > size / 2) std::abort();
  return 0;
}
