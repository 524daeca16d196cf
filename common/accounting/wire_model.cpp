#include "common/accounting/wire_model.h"

namespace actformer::accounting {

std::size_t WireModel::messages_for(std::size_t payload_bytes) const {
  const std::size_t single = kRtpsHeader + kInfoTs + kDataSubmessage;
  if (payload_bytes + single <= max_message_bytes) return 1;
  const std::size_t per_fragment = max_message_bytes - (kRtpsHeader + kInfoTs + kDataFragSubmessage);
  return (payload_bytes + per_fragment - 1) / per_fragment;
}

std::size_t WireModel::overhead_for(std::size_t payload_bytes) const {
  const std::size_t messages = messages_for(payload_bytes);
  const std::size_t submessage = messages == 1 ? kDataSubmessage : kDataFragSubmessage;
  return messages * (datagram_header_bytes + kRtpsHeader + kInfoTs + submessage);
}

}  // namespace actformer::accounting
