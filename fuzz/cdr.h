#pragma once
// Fuzz input as a DDS sample: deserialized by the same type support a DDS
// reader of the project uses (pubsub::type_support<T>().deserialize).

#include <cstddef>
#include <cstdint>
#include <optional>

#include "common/pubsub/messages.h"

namespace actformer::fuzz {

template <class T>
std::optional<T> from_cdr(const uint8_t* data, std::size_t size) {
  T sample;
  if (!pubsub::type_support<T>().deserialize(data, size, &sample)) return std::nullopt;
  return sample;
}

}  // namespace actformer::fuzz
