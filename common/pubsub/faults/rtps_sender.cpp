#include "common/pubsub/faults/rtps_sender.h"

#include <cstring>

#include "common/pubsub/faults/rtps_wire.h"

namespace actformer::pubsub {
namespace {

using namespace rtps_wire;

constexpr uint8_t kSpdpWriter[4] = {0x00, 0x01, 0x00, 0xc2};
constexpr std::size_t kMaxParticipantName = 256;

// The GUID and name in a PL_CDR parameter list [at, end).
std::optional<AnnouncedParticipant> participant_of(const uint8_t* data, std::size_t at, std::size_t end) {
  if (at + 4 > end || data[at] != 0x00 || (data[at + 1] != 0x02 && data[at + 1] != 0x03)) return std::nullopt;
  const bool little = data[at + 1] == 0x03;  // PL_CDR_LE
  at += 4;
  std::optional<RtpsGuidPrefix> prefix;
  std::optional<std::string> name;
  while (at + 4 <= end) {
    const uint16_t pid = read_u16(data + at, little), length = read_u16(data + at + 2, little);
    const std::size_t value = at + 4;
    if (pid == kPidSentinel || value + length > end) break;
    if (pid == kPidParticipantGuid && length >= 12) {
      prefix.emplace();
      std::memcpy(prefix->data(), data + value, 12);
    } else if (pid == kPidEntityName && length >= 4) {
      const uint32_t chars = read_u32(data + value, little);  // with its NUL
      if (chars >= 1 && chars <= kMaxParticipantName && 4 + chars <= length) name.emplace(reinterpret_cast<const char*>(data + value + 4), chars - 1);
    }
    at = value + length;
  }
  if (!prefix || !name) return std::nullopt;
  return AnnouncedParticipant{*prefix, *name};
}

}  // namespace

std::optional<RtpsGuidPrefix> rtps_sender(const uint8_t* data, std::size_t size) {
  if (size < kHeaderBytes || std::memcmp(data, "RTPS", 4) != 0) return std::nullopt;
  RtpsGuidPrefix prefix;
  std::memcpy(prefix.data(), data + kPrefixAt, prefix.size());
  return prefix;
}

std::optional<AnnouncedParticipant> announced_participant(const uint8_t* data, std::size_t size) {
  if (!rtps_sender(data, size)) return std::nullopt;
  std::size_t at = kHeaderBytes;
  while (at + 4 <= size) {
    const uint8_t id = data[at], flags = data[at + 1];
    const bool little = flags & kFlagLittleEndian;
    const uint16_t length = read_u16(data + at + 2, little);
    const std::size_t body = at + 4;
    const std::size_t end = length == 0 && id == kData ? size : body + length;
    if (end > size) return std::nullopt;
    if (id == kData && (flags & kFlagData) && end - body >= kWriterIdAt + 4 &&
        std::memcmp(data + body + kWriterIdAt, kSpdpWriter, 4) == 0) {
      std::size_t payload = body + kInlineQosBase + read_u16(data + body + 2, little);
      if (flags & kFlagInlineQos) payload = skip_parameters(data, payload, end, little);
      if (auto participant = participant_of(data, payload, end)) return participant;
    }
    if (end == size || length == 0) break;
    at = end;
  }
  return std::nullopt;
}

}  // namespace actformer::pubsub
