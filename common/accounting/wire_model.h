#pragma once
// An estimate of the bytes RTPS adds around a serialized sample on the wire.
// A sample larger than what fits in one message is sent as DATA_FRAG
// fragments; each fragment (or the single DATA message) pays an RTPS header,
// an INFO_TS submessage, the DATA/DATA_FRAG submessage header and, over UDP,
// the IPv4 + UDP headers. Acknowledgements, heartbeats and discovery are
// not included: this is the per-sample cost, not the link total.

#include <cstddef>

namespace actformer::accounting {

struct WireModel {
  std::size_t max_message_bytes = 65500;  // transport's max message size
  std::size_t datagram_header_bytes = 28;  // IPv4 (20) + UDP (8); 0 for shared memory

  static constexpr std::size_t kRtpsHeader = 20;
  static constexpr std::size_t kInfoTs = 12;
  static constexpr std::size_t kDataSubmessage = 24;      // header + fixed DATA fields
  static constexpr std::size_t kDataFragSubmessage = 36;  // header + fixed DATA_FRAG fields

  static WireModel udp() { return {}; }
  static WireModel shared_memory(std::size_t max_message_bytes) { return {max_message_bytes, 0}; }

  // Number of RTPS messages a sample of `payload_bytes` travels in.
  std::size_t messages_for(std::size_t payload_bytes) const;
  // Estimated header bytes added to a sample of `payload_bytes`.
  std::size_t overhead_for(std::size_t payload_bytes) const;
};

}  // namespace actformer::accounting
