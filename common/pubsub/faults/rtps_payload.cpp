#include "common/pubsub/faults/rtps_payload.h"

#include <cstring>

namespace actformer::pubsub {
namespace {

constexpr std::size_t kHeaderBytes = 20;  // "RTPS", version, vendor, GUID prefix
constexpr uint8_t kData = 0x15, kDataFrag = 0x16;
constexpr uint8_t kFlagLittleEndian = 0x01, kFlagInlineQos = 0x02;
constexpr uint16_t kPidSentinel = 0x0001;
// Where octetsToInlineQos counts from: after extraFlags and itself.
constexpr std::size_t kInlineQosBase = 4;
constexpr std::size_t kWriterIdAt = 8;  // extraFlags(2) octetsToInlineQos(2) readerId(4)

uint16_t read_u16(const uint8_t* p, bool little) {
  return little ? static_cast<uint16_t>(p[0] | (p[1] << 8)) : static_cast<uint16_t>((p[0] << 8) | p[1]);
}

bool user_writer(const uint8_t* writer_id) {
  const uint8_t kind = writer_id[3];
  return kind == 0x02 || kind == 0x03;  // user writer with / without key; builtin ones are 0xc2 / 0xc3
}

// The payload of one DATA or DATA_FRAG body [body, end); empty if none.
ByteRange payload_of(const uint8_t* data, std::size_t body, std::size_t end, uint8_t flags) {
  const bool little = flags & kFlagLittleEndian;
  if (end - body < kWriterIdAt + 4 || !user_writer(data + body + kWriterIdAt)) return {};
  std::size_t at = body + kInlineQosBase + read_u16(data + body + 2, little);
  if (flags & kFlagInlineQos) {
    while (at + 4 <= end) {
      const uint16_t pid = read_u16(data + at, little), length = read_u16(data + at + 2, little);
      at += 4 + length;
      if (pid == kPidSentinel) break;
    }
  }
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
