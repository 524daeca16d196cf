#pragma once
// The checksum every topic type ends with (`uint32 crc32`, docs/WIRE.md):
// the CRC-32 of the serialized sample, encapsulation header included, before
// those last four bytes, in the sample's byte order. 0 means "not computed"
// (a peer that does not check), so a computed 0 is sent as 1.

#include <cstddef>
#include <cstdint>

namespace actformer::pubsub {

// The smallest sample that carries a checksum: encapsulation header + field.
inline constexpr std::size_t kMinChecksummed = 8;

// The checksum `bytes[0, size)` should carry (size >= kMinChecksummed).
uint32_t payload_crc(const uint8_t* bytes, std::size_t size);
// The checksum field as stored in the sample.
uint32_t stored_crc(const uint8_t* bytes, std::size_t size);
// Writes `crc` into the sample's checksum field.
void store_crc(uint8_t* bytes, std::size_t size, uint32_t crc);
// True if the sample is too short to carry one, carries 0, or carries the right one.
bool crc_matches(const uint8_t* bytes, std::size_t size);

}  // namespace actformer::pubsub
