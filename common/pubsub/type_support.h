#pragma once
// What the pub/sub layer knows about one message type, independent of the
// backend: its name, its serialized size (what the bandwidth meter counts),
// its frame id and destination when it carries them, and how to copy it.
// type_support<T>() returns the single instance for each topic type
// (defined in messages.cpp for the generated IDL types). It serializes with
// Fast CDR alone: the Fast DDS type objects (pubsub/dds/dds_types.h) call
// it, so both backends put the same bytes on the wire and no node needs
// Fast DDS to build.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace actformer::pubsub {

class TypeSupport {
 public:
  virtual ~TypeSupport() = default;

  virtual const std::string& type_name() const = 0;
  // CDR serialized size including the 4-byte encapsulation, exactly what the
  // DDS type support serializes for this sample.
  virtual std::size_t serialized_size(const void* sample) const = 0;
  virtual std::optional<uint64_t> frame_id(const void* sample) const = 0;
  // For samples meant for one reader (QueryRequest -> "agent_<id>",
  // FeatureResponse -> "ego_<id>"); nullopt for broadcasts.
  virtual std::optional<std::string> destination(const void* sample) const = 0;
  // The DDS instance key as bytes; nullopt for unkeyed types.
  virtual std::optional<std::string> key(const void* sample) const = 0;
  virtual std::shared_ptr<void> create() const = 0;
  virtual std::shared_ptr<void> clone(const void* sample) const = 0;
  // Deserializes one serialized sample (encapsulation header first) exactly
  // as a DDS reader does. Never throws: false, and counted, if the checksum
  // does not match or the sample is malformed.
  virtual bool deserialize(const uint8_t* bytes, std::size_t size, void* sample) const = 0;
  // Serializes the sample (encapsulation header first, checksum last) into
  // `buffer`, as a writer sends it; its length, or 0 if it does not fit.
  virtual std::size_t serialize_to(const void* sample, uint8_t* buffer, std::size_t capacity) const = 0;
  // The same, into a vector of exactly serialized_size() bytes.
  std::vector<uint8_t> serialize(const void* sample) const {
    std::vector<uint8_t> bytes(serialized_size(sample));
    bytes.resize(serialize_to(sample, bytes.data(), bytes.size()));
    return bytes;
  }
  // Samples of this type dropped as malformed, by every reader in the process.
  virtual uint64_t malformed_samples() const = 0;
  // Samples of this type dropped because their crc32 field did not match.
  virtual uint64_t corrupt_samples() const = 0;
};

template <class T>
const TypeSupport& type_support();

}  // namespace actformer::pubsub
