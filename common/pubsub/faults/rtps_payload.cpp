#include "common/pubsub/faults/rtps_payload.h"

#include <cstring>

#include "common/pubsub/faults/rtps_wire.h"

namespace actformer::pubsub {
namespace {

using namespace rtps_wire;

bool user_writer(const uint8_t* writer_id) {
  const uint8_t kind = writer_id[3];
  return kind == 0x02 || kind == 0x03;  // user writer with / without key; builtin ones are 0xc2 / 0xc3
}

// The payload of one DATA or DATA_FRAG body [body, end); empty if none.
ByteRange payload_of(const uint8_t* data, std::size_t body, std::size_t end, uint8_t flags) {
  const bool little = flags & kFlagLittleEndian;
  if (end - body < kWriterIdAt + 4 || !user_writer(data + body + kWriterIdAt)) return {};
  std::size_t at = body + kInlineQosBase + read_u16(data + body + 2, little);
  if (flags & kFlagInlineQos) at = skip_parameters(data, at, end, little);
  return at < end ? ByteRange{at, end} : ByteRange{};
}

}  // namespace

std::vector<ByteRange> user_payload_ranges(const uint8_t* data, std::size_t size) {
  std::vector<ByteRange> ranges;
  if (size < kHeaderBytes || std::memcmp(data, "RTPS", 4) != 0) return ranges;
  std::size_t at = kHeaderBytes;
  while (at + 4 <= size) {
    const uint8_t id = data[at], flags = data[at + 1];
    const uint16_t length = read_u16(data + at + 2, flags & kFlagLittleEndian);
    const std::size_t body = at + 4;
    // Length 0 on DATA / DATA_FRAG: the submessage runs to the datagram's end.
    const std::size_t end = length == 0 && (id == kData || id == kDataFrag) ? size : body + length;
    if (end > size) break;
    if (id == kData || id == kDataFrag) {
      if (const ByteRange r = payload_of(data, body, end, flags); r.end > r.begin) ranges.push_back(r);
    }
    if (end == size || length == 0) break;
    at = end;
  }
  return ranges;
}

}  // namespace actformer::pubsub
