#pragma once
// Fuzz input as a DDS sample: deserialized by the same type support a DDS
// reader of the project uses (pubsub::type_support<T>().deserialize). The
// last four bytes (the crc32 field) are zeroed first, "not computed", so
// that mutations reach the decoders instead of stopping at the checksum,
// which has its own unit tests.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/pubsub/messages.h"

namespace actformer::fuzz {

template <class T>
std::optional<T> from_cdr(const uint8_t* data, std::size_t size) {
  std::vector<uint8_t> bytes(data, data + size);
  if (bytes.size() >= 8) std::fill(bytes.end() - 4, bytes.end(), 0);
  T sample;
  if (!pubsub::type_support<T>().deserialize(bytes.data(), bytes.size(), &sample)) return std::nullopt;
  return sample;
}

}  // namespace actformer::fuzz
