#include "common/pubsub/messages.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstring>
#include <limits>
#include <mutex>

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <zlib.h>

#include "actformer/msg/agent_posePubSubTypes.h"
#include "actformer/msg/detectionsPubSubTypes.h"
#include "actformer/msg/link_statsPubSubTypes.h"
#include "actformer/msg/node_readyPubSubTypes.h"
#include "actformer/msg/queryPubSubTypes.h"
#include "actformer/msg/world_statePubSubTypes.h"
#include "common/pubsub/type_support.h"

namespace actformer::pubsub {
namespace {

// Every topic type ends with `uint32 crc32`: the CRC-32 of the serialized
// sample (encapsulation header included) before those last four bytes, in
// the sample's byte order; 0 means "not computed" (a peer that does not
// check). Writers fill it in; readers drop a sample whose non-zero checksum
// does not match, so a datagram corrupted past the link's own checks is
// never decoded.
uint32_t payload_crc(const uint8_t* bytes, uint32_t length) {
  const uint32_t crc = static_cast<uint32_t>(crc32(0L, bytes, length - 4));
  return crc == 0 ? 1 : crc;  // 0 is reserved for "not computed"
}

bool little_endian_payload(const uint8_t* bytes) { return (bytes[1] & 1) != 0; }  // CDR_LE / PL_CDR_LE

uint32_t read_crc_field(const uint8_t* bytes, uint32_t length) {
  const uint8_t* p = bytes + length - 4;
  return little_endian_payload(bytes) ? p[0] | p[1] << 8 | p[2] << 16 | static_cast<uint32_t>(p[3]) << 24
                                      : p[3] | p[2] << 8 | p[1] << 16 | static_cast<uint32_t>(p[0]) << 24;
}

void write_crc_field(uint8_t* bytes, uint32_t length, uint32_t crc) {
  uint8_t* p = bytes + length - 4;
  for (int i = 0; i < 4; ++i) p[little_endian_payload(bytes) ? i : 3 - i] = static_cast<uint8_t>(crc >> (8 * i));
}

constexpr uint32_t kMinChecked = 8;  // encapsulation header + the checksum field

// The generated type support with a checksum, and with a deserializer that
// never throws: the generated one catches only NotEnoughMemoryException, so
// any other Fast CDR exception (a boolean byte other than 0 or 1, say) or a
// bad_alloc from a forged sequence length would escape into the transport's
// thread. A malformed or corrupt sample is dropped and counted instead.
template <class DdsType>
class GuardedDdsType final : public DdsType {
 public:
  GuardedDdsType(std::atomic<uint64_t>* malformed, std::atomic<uint64_t>* corrupt) : malformed_(malformed), corrupt_(corrupt) {}

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    if (!DdsType::serialize(data, payload)) return false;
    if (payload->length >= kMinChecked) write_crc_field(payload->data, payload->length, payload_crc(payload->data, payload->length));
    return true;
  }

  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    if (payload->length >= kMinChecked) {
      const uint32_t stored = read_crc_field(payload->data, payload->length);
      if (stored != 0 && stored != payload_crc(payload->data, payload->length)) {
        ++*corrupt_;
        return false;
      }
    }
    try {
      if (DdsType::deserialize(payload, data)) return true;
    } catch (...) {
    }
    ++*malformed_;
    return false;
  }

 private:
  std::atomic<uint64_t>* malformed_;
  std::atomic<uint64_t>* corrupt_;
};

template <class T, class DdsType>
class GeneratedTypeSupport final : public TypeSupport {
 public:
  GeneratedTypeSupport() : name_(DdsType().getName()) {}

  const std::string& type_name() const override { return name_; }

  std::size_t serialized_size(const void* sample) const override {
    return dds_type_.getSerializedSizeProvider(const_cast<void*>(sample))();
  }

  std::optional<uint64_t> frame_id(const void* sample) const override {
    if constexpr (requires(const T& t) { t.frame_id(); }) return static_cast<const T*>(sample)->frame_id();
    return std::nullopt;
  }

  std::optional<std::string> destination(const void* sample) const override {
    const T& t = *static_cast<const T*>(sample);
    if constexpr (requires { t.target_agent_id(); }) return "agent_" + std::to_string(t.target_agent_id());
    if constexpr (requires { t.request_id(); t.ego_id(); }) return "ego_" + std::to_string(t.ego_id());
    return std::nullopt;
  }

  std::optional<std::string> key(const void* sample) const override {
    if (!dds_type_.m_isGetKeyDefined) return std::nullopt;
    eprosima::fastrtps::rtps::InstanceHandle_t handle;
    std::lock_guard lock(key_mutex_);  // the generated getKey uses a member buffer
    dds_type_.getKey(const_cast<void*>(sample), &handle, false);
    return std::string(reinterpret_cast<const char*>(&handle.value[0]), 16);
  }

  std::shared_ptr<void> create() const override { return std::make_shared<T>(); }
  std::shared_ptr<void> clone(const void* sample) const override {
    return std::make_shared<T>(*static_cast<const T*>(sample));
  }
  eprosima::fastdds::dds::TopicDataType* new_dds_type() const override {
    return new GuardedDdsType<DdsType>(&malformed_, &corrupt_);
  }

  bool deserialize(const uint8_t* bytes, std::size_t size, void* sample) const override {
    if (size > std::numeric_limits<uint32_t>::max()) return false;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(size));
    if (size > 0) std::memcpy(payload.data, bytes, size);
    payload.length = static_cast<uint32_t>(size);
    GuardedDdsType<DdsType> type(&malformed_, &corrupt_);
    return type.deserialize(&payload, sample);
  }
  uint64_t malformed_samples() const override { return malformed_; }
  uint64_t corrupt_samples() const override { return corrupt_; }

  std::vector<uint8_t> serialize(const void* sample) const override {
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(serialized_size(sample)));
    if (!dds_type_.serialize(const_cast<void*>(sample), &payload)) return {};
    return std::vector<uint8_t>(payload.data, payload.data + payload.length);
  }

 private:
  std::string name_;
  // getKey and getSerializedSizeProvider are non-const in the generated API
  // but do not modify the type object.
  mutable GuardedDdsType<DdsType> dds_type_{&malformed_, &corrupt_};
  mutable std::mutex key_mutex_;
  mutable std::atomic<uint64_t> malformed_{0};
  mutable std::atomic<uint64_t> corrupt_{0};
};

}  // namespace

#define ACTFORMER_TYPE_SUPPORT(Type)                                                 \
  template <>                                                                        \
  const TypeSupport& type_support<msg::Type>() {                                     \
    static const GeneratedTypeSupport<msg::Type, msg::Type##PubSubType> instance;    \
    return instance;                                                                 \
  }

ACTFORMER_TYPE_SUPPORT(WorldState)
ACTFORMER_TYPE_SUPPORT(AgentPose)
ACTFORMER_TYPE_SUPPORT(QueryRequest)
ACTFORMER_TYPE_SUPPORT(FeatureResponse)
ACTFORMER_TYPE_SUPPORT(Detections)
ACTFORMER_TYPE_SUPPORT(LinkStats)
ACTFORMER_TYPE_SUPPORT(FrameDone)
ACTFORMER_TYPE_SUPPORT(NodeReady)

#undef ACTFORMER_TYPE_SUPPORT

namespace {

// `count` summed over every topic type's support.
uint64_t sum_over_types(uint64_t (TypeSupport::*count)() const) {
  const TypeSupport* types[] = {&type_support<msg::WorldState>(), &type_support<msg::AgentPose>(),
                                &type_support<msg::QueryRequest>(), &type_support<msg::FeatureResponse>(),
                                &type_support<msg::Detections>(), &type_support<msg::LinkStats>(),
                                &type_support<msg::FrameDone>(), &type_support<msg::NodeReady>()};
  uint64_t total = 0;
  for (const TypeSupport* type : types) total += (type->*count)();
  return total;
}

}  // namespace

bool reports_frame_paths(const std::string& node_name) {
  for (const std::string prefix : {"ego_", "agent_"}) {
    if (node_name.size() > prefix.size() && node_name.compare(0, prefix.size(), prefix) == 0 &&
        std::all_of(node_name.begin() + prefix.size(), node_name.end(), [](unsigned char c) { return std::isdigit(c); })) {
      return true;
    }
  }
  return false;
}

uint64_t corrupt_samples_total() { return sum_over_types(&TypeSupport::corrupt_samples); }
uint64_t malformed_samples_total() { return sum_over_types(&TypeSupport::malformed_samples); }

}  // namespace actformer::pubsub
