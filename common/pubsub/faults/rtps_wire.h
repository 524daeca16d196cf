#pragma once
// The few RTPS wire facts the fault injector reads datagrams by (RTPS 2.x,
// section 9): the header, the DATA submessage's layout, its flags and the
// parameter ids it looks at, and byte-order aware integer reads. Callers
// check bounds before reading.

#include <cstddef>
#include <cstdint>

namespace actformer::pubsub::rtps_wire {

inline constexpr std::size_t kHeaderBytes = 20;  // "RTPS", version, vendor, GUID prefix
inline constexpr std::size_t kPrefixAt = 8;      // the GUID prefix in the header
inline constexpr uint8_t kData = 0x15, kDataFrag = 0x16;
inline constexpr uint8_t kFlagLittleEndian = 0x01, kFlagInlineQos = 0x02, kFlagData = 0x04;
// In a DATA / DATA_FRAG body: extraFlags(2) octetsToInlineQos(2) readerId(4) writerId(4) ...
inline constexpr std::size_t kWriterIdAt = 8;
// Where octetsToInlineQos counts from: after extraFlags and itself.
inline constexpr std::size_t kInlineQosBase = 4;
inline constexpr uint16_t kPidSentinel = 0x0001, kPidParticipantGuid = 0x0050, kPidEntityName = 0x0062;

inline uint16_t read_u16(const uint8_t* p, bool little) {
  return little ? static_cast<uint16_t>(p[0] | (p[1] << 8)) : static_cast<uint16_t>((p[0] << 8) | p[1]);
}
inline uint32_t read_u32(const uint8_t* p, bool little) {
  return little ? p[0] | p[1] << 8 | p[2] << 16 | static_cast<uint32_t>(p[3]) << 24
                : p[3] | p[2] << 8 | p[1] << 16 | static_cast<uint32_t>(p[0]) << 24;
}

// Skips a parameter list (inline QoS) starting at `at`, up to its sentinel;
// `end` on damage.
inline std::size_t skip_parameters(const uint8_t* data, std::size_t at, std::size_t end, bool little) {
  while (at + 4 <= end) {
    const uint16_t pid = read_u16(data + at, little), length = read_u16(data + at + 2, little);
    at += 4 + length;
    if (pid == kPidSentinel) return at;
  }
  return end;
}

}  // namespace actformer::pubsub::rtps_wire
