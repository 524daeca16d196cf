#include "common/pubsub/payload_crc.h"

#include <zlib.h>

namespace actformer::pubsub {
namespace {

bool little_endian_payload(const uint8_t* bytes) { return (bytes[1] & 1) != 0; }  // CDR_LE / PL_CDR_LE

}  // namespace

uint32_t payload_crc(const uint8_t* bytes, std::size_t size) {
  const uint32_t crc = static_cast<uint32_t>(crc32(0L, bytes, static_cast<uInt>(size - 4)));
  return crc == 0 ? 1 : crc;  // 0 is reserved for "not computed"
}

uint32_t stored_crc(const uint8_t* bytes, std::size_t size) {
  const uint8_t* p = bytes + size - 4;
  return little_endian_payload(bytes) ? p[0] | p[1] << 8 | p[2] << 16 | static_cast<uint32_t>(p[3]) << 24
                                      : p[3] | p[2] << 8 | p[1] << 16 | static_cast<uint32_t>(p[0]) << 24;
}

void store_crc(uint8_t* bytes, std::size_t size, uint32_t crc) {
  uint8_t* p = bytes + size - 4;
  for (int i = 0; i < 4; ++i) p[little_endian_payload(bytes) ? i : 3 - i] = static_cast<uint8_t>(crc >> (8 * i));
}

bool crc_matches(const uint8_t* bytes, std::size_t size) {
  if (size < kMinChecksummed) return true;
  const uint32_t stored = stored_crc(bytes, size);
  return stored == 0 || stored == payload_crc(bytes, size);
}

}  // namespace actformer::pubsub
