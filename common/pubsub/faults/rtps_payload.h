#pragma once
// Where the user data is in one RTPS datagram: the byte ranges of the
// serialized payloads of its DATA and DATA_FRAG submessages written by user
// (not builtin) writers. The fault injector corrupts only those bytes for
// `corrupt=`: what a sample checksum must catch. RTPS headers, heartbeats,
// acknowledgements and discovery have no checksum of their own (UDP's
// checksum guards them on a real link); a flipped byte there can wedge a
// reliable stream for good, which `corrupt_any=` shows on purpose.
//
// Never reads outside [data, data + size); a malformed or truncated
// datagram yields the ranges found before the damage. Encrypted
// (DDS-Security) submessages hold no visible payload.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace actformer::pubsub {

struct ByteRange {
  std::size_t begin = 0, end = 0;  // [begin, end) within the datagram
};

std::vector<ByteRange> user_payload_ranges(const uint8_t* data, std::size_t size);

}  // namespace actformer::pubsub
