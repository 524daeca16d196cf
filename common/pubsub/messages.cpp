#include "common/pubsub/messages.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstring>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/NotEnoughMemoryException.h>

#include "common/pubsub/payload_crc.h"
#include "common/pubsub/type_support.h"

namespace actformer::pubsub {
namespace {

namespace cdr = eprosima::fastcdr;

// The type support of a generated IDL type, on Fast CDR: the same calls, in
// the same order, as the generated Fast DDS type support makes, so the bytes
// are the ones a DDS writer sends. The deserializer never throws: the
// generated one catches only NotEnoughMemoryException, so any other Fast CDR
// exception (a boolean byte other than 0 or 1, say) or a bad_alloc from a
// forged sequence length would escape into the transport's thread. A
// malformed or corrupt sample is dropped and counted instead.
template <class T>
class GeneratedTypeSupport final : public TypeSupport {
 public:
  explicit GeneratedTypeSupport(std::string name) : name_(std::move(name)) {}

  const std::string& type_name() const override { return name_; }

  std::size_t serialized_size(const void* sample) const override {
    return T::getCdrSerializedSize(*static_cast<const T*>(sample)) + 4;  // + encapsulation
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

  // The key fields in big-endian CDR, as DDS hashes them (unhashed here:
  // only equality matters to the in-process bus).
  std::optional<std::string> key(const void* sample) const override {
    if (!T::isKeyDefined()) return std::nullopt;
    std::string bytes(T::getKeyMaxCdrSerializedSize(), '\0');
    cdr::FastBuffer buffer(bytes.data(), bytes.size());
    cdr::Cdr ser(buffer, cdr::Cdr::BIG_ENDIANNESS);
    static_cast<const T*>(sample)->serializeKey(ser);
    bytes.resize(ser.getSerializedDataLength());
    return bytes;
  }

  std::shared_ptr<void> create() const override { return std::make_shared<T>(); }
  std::shared_ptr<void> clone(const void* sample) const override {
    return std::make_shared<T>(*static_cast<const T*>(sample));
  }

  bool deserialize(const uint8_t* bytes, std::size_t size, void* sample) const override {
    if (!crc_matches(bytes, size)) {
      ++corrupt_;
      return false;
    }
    try {
      // Fast CDR reads through a non-const buffer but does not write to it.
      cdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<uint8_t*>(bytes)), size);
      cdr::Cdr deser(buffer, cdr::Cdr::DEFAULT_ENDIAN, cdr::Cdr::DDS_CDR);
      deser.read_encapsulation();
      static_cast<T*>(sample)->deserialize(deser);
      return true;
    } catch (...) {
    }
    ++malformed_;
    return false;
  }

  std::size_t serialize_to(const void* sample, uint8_t* out, std::size_t capacity) const override {
    std::size_t length = 0;
    try {
      cdr::FastBuffer buffer(reinterpret_cast<char*>(out), capacity);
      cdr::Cdr ser(buffer, cdr::Cdr::DEFAULT_ENDIAN, cdr::Cdr::DDS_CDR);
      ser.serialize_encapsulation();
      static_cast<const T*>(sample)->serialize(ser);
      length = ser.getSerializedDataLength();
    } catch (const cdr::exception::NotEnoughMemoryException&) {
      return 0;
    }
    if (length >= kMinChecksummed) store_crc(out, length, payload_crc(out, length));
    return length;
  }

  uint64_t malformed_samples() const override { return malformed_; }
  uint64_t corrupt_samples() const override { return corrupt_; }

 private:
  std::string name_;
  mutable std::atomic<uint64_t> malformed_{0};
  mutable std::atomic<uint64_t> corrupt_{0};
};

}  // namespace

#define ACTFORMER_TYPE_SUPPORT(Type)                                                 \
  template <>                                                                        \
  const TypeSupport& type_support<msg::Type>() {                                     \
    static const GeneratedTypeSupport<msg::Type> instance{"actformer::msg::" #Type};  \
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
